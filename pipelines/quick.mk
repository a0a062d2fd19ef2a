# The quick preset: prepared states (make prepare) and the demo (make demo).
QUICK_INI  := data/scenes/quick.ini
PREPARED   := data/prepared/quick-sheared.h5
PREP_RUN   := runs/prepare
DEMO_RUN   := runs/demo
DEMO_TIME  ?= 13
# Every shear stage keeps a rolling restart and resumes from it when rerun after an interruption.
# The preparation runs are serial: SHEAR_THREADS=2 gives each a team of two threads (the same
# bits for any thread count); by default a job has one thread, as `make -j` expects.
SHEAR_THREADS ?=
SHEAR      := bin/shear --resume true --output.checkpoint_every 0.25 $(if $(SHEAR_THREADS),--run.threads $(SHEAR_THREADS))

.PHONY: prepare demo
# Compact (pack), run in fast (V = 0.4 to 22 % strain; CALIBRATION-NOTES.md found a run-in
# essential), settle into stick-slip at 10x the preset's velocity (a few cycles, quickly), then
# shear at the preset's velocity (the paper's 0.004) for 30 t0, five cycles or more.
PRESET_V := $$(sed -n 's/^velocity *= *//p' $(QUICK_INI))
prepare: bin/pack bin/shear
	@mkdir -p $(PREP_RUN) data/prepared
	bin/pack --config $(QUICK_INI) --seed 1 --out $(PREP_RUN)/packed.h5
	$(SHEAR) --in $(PREP_RUN)/packed.h5 --out $(PREP_RUN)/runin.h5 --duration 3 --drive.velocity 0.4
	$(SHEAR) --in $(PREP_RUN)/runin.h5 --out $(PREP_RUN)/settled.h5 --duration 4 --drive.velocity 0.04 \
	  --series $(PREP_RUN)/settled-series.h5
	$(SHEAR) --in $(PREP_RUN)/settled.h5 --out $(PREP_RUN)/sheared.h5 --duration 30 \
	  --drive.velocity $(PRESET_V) --series $(PREP_RUN)/sheared-series.h5
	cp $(PREP_RUN)/sheared.h5 $(PREPARED)

# From the prepared state: several stick-slip cycles, slip events, mu(t) plot.
demo: $(DEMO_RUN)/mu.png
$(DEMO_RUN)/series.h5: $(PREPARED) bin/shear
	@mkdir -p $(DEMO_RUN)
	$(SHEAR) --in $(PREPARED) --out $(DEMO_RUN)/end.h5 --duration $(DEMO_TIME) --series $@ \
	  --output.stick_fraction 0.7
$(DEMO_RUN)/mu.png: $(DEMO_RUN)/series.h5 pipelines/plot_friction.py
	$(PYTHON) pipelines/plot_friction.py $< $@ --title "quick preset: reference stick-slip"

# The paper preset (about 8,600 spheres, V = 0.004): the quick preset's protocol (compact, run
# in, settle at 0.04, 30 t0 of reference at 0.004); states stay in runs/paper (not shipped:
# the reference run alone takes about 40 minutes on one core).
PAPER_INI := data/scenes/paper.ini
PAPER_RUN := runs/paper
.PHONY: prepare-paper
prepare-paper: bin/pack bin/shear
	@mkdir -p $(PAPER_RUN)
	bin/pack --config $(PAPER_INI) --seed 1 --out $(PAPER_RUN)/packed.h5
	$(SHEAR) --in $(PAPER_RUN)/packed.h5 --out $(PAPER_RUN)/runin.h5 --duration 3 --drive.velocity 0.4
	$(SHEAR) --in $(PAPER_RUN)/runin.h5 --out $(PAPER_RUN)/settled.h5 --duration 4 --drive.velocity 0.04 \
	  --series $(PAPER_RUN)/settled-series.h5
	$(SHEAR) --in $(PAPER_RUN)/settled.h5 --out $(PAPER_RUN)/sheared.h5 --duration 30 --drive.velocity 0.004 \
	  --series $(PAPER_RUN)/sheared-series.h5
