# Triggered slip (the paper's Fig. 3 and its supplementary comparisons): perturbed
# continuations of stick-phase checkpoints, their references and null ensembles, clock advance
# and threshold strain. Every simulation is its own target, so `make -j` runs them side by side
# and `LAUNCH="srun -n1 -c1"` sends each to a Slurm cluster; a changed input reruns only what
# depends on it. The simulation tools are order-only prerequisites (the cheap tables are not):
# rebuilding them (a refactoring, a
# faster engine) does not throw away finished runs; after a change of physics, remove
# runs/SCENE/triggering (or run make -B) to redo them.
#
# SCENE=quick (default) starts from data/prepared/events (stick checkpoints of the prepared quick
# state, made by `make prepare-events`); SCENE=paper from runs/paper/events (`make prepare-paper`
# then `make prepare-events SCENE=paper`).
SCENE        ?= quick
SCENES       := quick paper
# Any other value (a typo) would silently run the quick preset's events into runs/SCENE/.
ifneq ($(words $(SCENE)) $(filter $(SCENE),$(SCENES)),1 $(SCENE))
$(error SCENE '$(SCENE)' is not a preset; the presets: $(SCENES))
endif
LAUNCH       ?=
ifeq ($(SCENE),paper)
EVENT_DIR    := runs/paper/events
else
EVENT_DIR    := data/prepared/events
endif
TRIG_RUN     := runs/$(SCENE)/triggering
# The three reference events of Fig. 3a: stick phases long enough (recurrence 6.5..8.7 t0) that
# the 30 % left after the checkpoint is well above the noise floor (docs/triggering.md).
FIG3_EVENTS  ?= $(patsubst $(EVENT_DIR)/%.h5,%,$(wildcard $(EVENT_DIR)/event*.h5))
# Fig. 3b and the supplementary runs use the second event (event2: the quietest null ensemble, floor 0.05).
FIG3B_EVENT  ?= $(word 2,$(FIG3_EVENTS) $(FIG3_EVENTS))
AMPLITUDES   ?= 1e-7 1e-6 2e-6 3e-6 4e-6 5e-6 6e-6 7e-6 8e-6 9e-6 1e-5
# The strain is A F / c: at 250 and 500 Hz the paper's amplitudes reach only 1.2e-6 and 2.4e-6,
# below the thresholds at the other frequencies, so those sweeps go on to 4e-5 L0 (strain up to
# about 5e-6 at 250 Hz) to find out whether a threshold exists there at all.
AMPLITUDES_LOW_F ?= 1.5e-5 2e-5 3e-5 4e-5
LOW_FREQUENCIES  ?= 250 500
amplitudes_at = $(AMPLITUDES) $(if $(filter $(1),$(LOW_FREQUENCIES)),$(AMPLITUDES_LOW_F))
FREQUENCIES  ?= 250 500 800 1000 1500 2000
NULL_SEEDS   ?= 1 2 3 4
# Null members that change the time step by 1e-12 instead (time.dt_fraction = 0.2 of the preset).
NULL_DT      ?= 0.2000000000002 0.1999999999998
# The sweeps read the series and the layer's contacts, never the grains' orientations, which
# nothing in the physics reads either: only the bonded blocks integrate theirs (same bits).
PERTURB      := bin/perturb -q --resume true --output.checkpoint_every 0.25 --run.orientations bonded
CLOCK        := bin/clock-advance -q

# $(call run_dir,EVENT,FREQ,DIR,DUR): the folder of one sweep.
run_dir = $(TRIG_RUN)/$(1)/f$(2)-$(3)-d$(4)

# The layer's K and rho at the start checkpoint, measured once per event.
$(TRIG_RUN)/%/modulus.h5: $(EVENT_DIR)/%.h5 | bin/probe-modulus
	@mkdir -p $(@D)
	$(LAUNCH) bin/probe-modulus -q --in $< --out $@

# The reference: the same continuation without vibration.
$(TRIG_RUN)/%/reference.h5: $(EVENT_DIR)/%.h5 | bin/perturb
	@mkdir -p $(@D)
	$(LAUNCH) $(PERTURB) --in $< --amplitude 0 --out $(@D)/reference-end.h5 --series $@ > $(@D)/reference.log

# Null ensemble: round-off-sized random displacements of the gouge, and round-off changes of dt.
define null_rules
$(TRIG_RUN)/$(1)/null-s$(2).h5: $(EVENT_DIR)/$(1).h5 | bin/perturb
	@mkdir -p $$(@D)
	$$(LAUNCH) $$(PERTURB) --in $$< --amplitude 0 --null.jitter 1e-12 --null.seed $(2) \
	  --out $$(@D)/null-s$(2)-end.h5 --series $$@ > $$(@D)/null-s$(2).log
endef
define null_dt_rules
$(TRIG_RUN)/$(1)/null-dt$(2).h5: $(EVENT_DIR)/$(1).h5 | bin/perturb
	@mkdir -p $$(@D)
	$$(LAUNCH) $$(PERTURB) --in $$< --amplitude 0 --time.dt_fraction $(2) \
	  --out $$(@D)/null-dt$(2)-end.h5 --series $$@ > $$(@D)/null-dt$(2).log
endef
null_files = $(foreach s,$(NULL_SEEDS),$(TRIG_RUN)/$(1)/null-s$(s).h5) \
             $(foreach d,$(NULL_DT),$(TRIG_RUN)/$(1)/null-dt$(d).h5)

# One perturbed run: $(call perturbed_rule,EVENT,FREQ,DIR,DUR,AMPLITUDE).
define perturbed_rule
$(call run_dir,$(1),$(2),$(3),$(4))/a$(5).h5: $(EVENT_DIR)/$(1).h5 $(TRIG_RUN)/$(1)/modulus.h5 | bin/perturb
	@mkdir -p $$(@D)
	$$(LAUNCH) $$(PERTURB) --in $$< --modulus $(TRIG_RUN)/$(1)/modulus.h5 --amplitude $(5) --frequency $(2) \
	  --direction $(3) --vibration.duration $(4) --out $$(@D)/a$(5)-end.h5 --series $$@ > $$(@D)/a$(5).log
endef
sweep_files = $(foreach a,$(call amplitudes_at,$(2)),$(call run_dir,$(1),$(2),$(3),$(4))/a$(a).h5)

TRIG_EVENTS := $(sort $(FIG3_EVENTS) $(FIG3B_EVENT))
$(foreach e,$(TRIG_EVENTS),$(foreach s,$(NULL_SEEDS),$(eval $(call null_rules,$(e),$(s)))))
$(foreach e,$(TRIG_EVENTS),$(foreach d,$(NULL_DT),$(eval $(call null_dt_rules,$(e),$(d)))))
# Sweeps: Fig. 3a (every event, 1000 Hz, Y, 0.1 t0), Fig. 3b (one event, every frequency),
# the supplementary comparisons (one event: X and Z; durations 0.05 and 0.2 t0).
# figS-directions repeats X and Z for every event of Fig. 3a (is Y the most effective everywhere?).
SWEEPS := $(foreach e,$(FIG3_EVENTS),$(e):1000:y:0.1) $(foreach f,$(FREQUENCIES),$(FIG3B_EVENT):$(f):y:0.1) \
          $(FIG3B_EVENT):1000:y:0.05 $(FIG3B_EVENT):1000:y:0.2 \
          $(foreach e,$(FIG3_EVENTS),$(e):1000:x:0.1 $(e):1000:z:0.1)
sweep_words = $(subst :, ,$(1))
$(foreach w,$(sort $(SWEEPS)),$(foreach a,$(call amplitudes_at,$(word 2,$(call sweep_words,$(w)))),$(eval $(call perturbed_rule,$(word 1,$(call sweep_words,$(w))),$(word 2,$(call sweep_words,$(w))),$(word 3,$(call sweep_words,$(w))),$(word 4,$(call sweep_words,$(w))),$(a)))))

# The vibration later in the stick phase (the checkpoints are at 70 %): one event at 1000 Hz,
# Y, 0.1 t0, starting at STICK_FRACTIONS of its phase. There the vibration meets a state reached
# by chaotic evolution from the checkpoint, so one run per strain is one realization
# (docs/triggering.md): twins of the null ensemble's jitter (seeds NULL_SEEDS) are vibrated too,
# at TWIN_AMPLITUDES, each timed by clock-advance against its own null member.
# $(call fraction_rule,EVENT,FRACTION,AMPLITUDE[,TWIN_SEED])
STICK_FRACTIONS ?= 0.8 0.9
TWIN_AMPLITUDES ?= 1e-6 3e-6 5e-6 1e-5
fraction_name = $(if $(4),twin$(4)-)a$(3)
define fraction_rule
$(TRIG_RUN)/$(1)/f1000-y-d0.1-at$(2)/$(call fraction_name,$(1),$(2),$(3),$(4)).h5: $(EVENT_DIR)/$(1).h5 $(TRIG_RUN)/$(1)/modulus.h5 | bin/perturb
	@mkdir -p $$(@D)
	$$(LAUNCH) $$(PERTURB) --in $$< --modulus $(TRIG_RUN)/$(1)/modulus.h5 --amplitude $(3) --frequency 1000 \
	  --direction y --vibration.duration 0.1 --vibration.start_fraction $(2) $(if $(4),--null.jitter 1e-12 --null.seed $(4)) \
	  --out $$(@D)/$(call fraction_name,$(1),$(2),$(3),$(4))-end.h5 --series $$@ > $$(@D)/$(call fraction_name,$(1),$(2),$(3),$(4)).log
endef
$(foreach f,$(STICK_FRACTIONS),$(foreach a,$(AMPLITUDES),$(eval $(call fraction_rule,$(FIG3B_EVENT),$(f),$(a)))))
$(foreach f,$(STICK_FRACTIONS),$(foreach a,$(TWIN_AMPLITUDES),$(foreach s,$(NULL_SEEDS),$(eval $(call fraction_rule,$(FIG3B_EVENT),$(f),$(a),$(s))))))
FIGF_RUNS := $(call sweep_files,$(FIG3B_EVENT),1000,y,0.1) \
             $(foreach f,$(STICK_FRACTIONS),$(foreach a,$(AMPLITUDES),$(TRIG_RUN)/$(FIG3B_EVENT)/f1000-y-d0.1-at$(f)/a$(a).h5)) \
             $(foreach f,$(STICK_FRACTIONS),$(foreach a,$(TWIN_AMPLITUDES),$(foreach s,$(NULL_SEEDS),$(TRIG_RUN)/$(FIG3B_EVENT)/f1000-y-d0.1-at$(f)/twin$(s)-a$(a).h5)))

event_inputs = $(TRIG_RUN)/$(1)/reference.h5 $(call null_files,$(1))

# $(call clock_table,OUT.csv,EVENTS,SWEEP-FILES): clock-advance over a set of runs.
define clock_table
	@test -n "$(strip $(2))" || { echo "no events in $(EVENT_DIR): run make prepare-events SCENE=$(SCENE) first$(if $(filter paper,$(SCENE)), (after make prepare-paper))" >&2; exit 1; }
	@mkdir -p $(dir $(1))
	$(CLOCK) --reference $(foreach e,$(2),$(TRIG_RUN)/$(e)/reference.h5) \
	  --perturbed $(foreach e,$(2),$(call null_files,$(e))) $(3) --out $(1) | tee $(basename $(1)).txt
endef

FIG3A_RUNS := $(foreach e,$(FIG3_EVENTS),$(call sweep_files,$(e),1000,y,0.1))
FIG3B_RUNS := $(foreach f,$(FREQUENCIES),$(call sweep_files,$(FIG3B_EVENT),$(f),y,0.1))
FIGS_RUNS  := $(foreach d,x y z,$(call sweep_files,$(FIG3B_EVENT),1000,$(d),0.1)) \
              $(foreach t,0.05 0.2,$(call sweep_files,$(FIG3B_EVENT),1000,y,$(t)))
FIGD_RUNS  := $(foreach e,$(FIG3_EVENTS),$(foreach d,x y z,$(call sweep_files,$(e),1000,$(d),0.1)))
FIG_DIR    := runs/$(SCENE)/figures

$(FIG_DIR)/fig3a.csv: $(FIG3A_RUNS) $(foreach e,$(FIG3_EVENTS),$(call event_inputs,$(e))) bin/clock-advance
	$(call clock_table,$@,$(FIG3_EVENTS),$(FIG3A_RUNS))
$(FIG_DIR)/fig3b.csv: $(FIG3B_RUNS) $(call event_inputs,$(FIG3B_EVENT)) bin/clock-advance
	$(call clock_table,$@,$(FIG3B_EVENT),$(FIG3B_RUNS))
$(FIG_DIR)/figS-vibration.csv: $(FIGS_RUNS) $(call event_inputs,$(FIG3B_EVENT)) bin/clock-advance
	$(call clock_table,$@,$(FIG3B_EVENT),$(FIGS_RUNS))

$(FIG_DIR)/figS-directions.csv: $(FIGD_RUNS) $(foreach e,$(FIG3_EVENTS),$(call event_inputs,$(e))) bin/clock-advance
	$(call clock_table,$@,$(FIG3_EVENTS),$(FIGD_RUNS))

$(FIG_DIR)/figS-stick-fraction.csv: $(FIGF_RUNS) $(call event_inputs,$(FIG3B_EVENT)) bin/clock-advance
	$(call clock_table,$@,$(FIG3B_EVENT),$(FIGF_RUNS))

$(FIG_DIR)/fig3a.png: $(FIG_DIR)/fig3a.csv pipelines/plot_clock_advance.py
	$(PYTHON) pipelines/plot_clock_advance.py fig3a $< $@
$(FIG_DIR)/fig3b.png: $(FIG_DIR)/fig3b.csv pipelines/plot_clock_advance.py
	$(PYTHON) pipelines/plot_clock_advance.py fig3b $< $@
$(FIG_DIR)/figS-vibration.png: $(FIG_DIR)/figS-vibration.csv pipelines/plot_clock_advance.py
	$(PYTHON) pipelines/plot_clock_advance.py figS-vibration $< $@
$(FIG_DIR)/figS-directions.png: $(FIG_DIR)/figS-directions.csv pipelines/plot_clock_advance.py
	$(PYTHON) pipelines/plot_clock_advance.py figS-directions $< $@
$(FIG_DIR)/figS-stick-fraction.png: $(FIG_DIR)/figS-stick-fraction.csv pipelines/plot_clock_advance.py
	$(PYTHON) pipelines/plot_clock_advance.py figS-stick-fraction $< $@

.PHONY: fig3a fig3b figS-vibration figS-directions figS-stick-fraction prepare-events
fig3a: $(FIG_DIR)/fig3a.png
fig3b: $(FIG_DIR)/fig3b.png
figS-vibration: $(FIG_DIR)/figS-vibration.png
figS-directions: $(FIG_DIR)/figS-directions.png
figS-stick-fraction: $(FIG_DIR)/figS-stick-fraction.png

# Stick-phase checkpoints of the prepared state at 70 % of each phase (the paper's), from a
# 40 t0 reference continuation; pipelines/select_events.py keeps the three longest phases
# whose microslips stay clear of the match level, as event1..3 (docs/triggering.md).
EVENT_SOURCE_quick := $(PREPARED)
EVENT_SOURCE_paper := runs/paper/sheared.h5
EVENT_SCAN := runs/$(SCENE)/event-scan
prepare-events: bin/shear
	@mkdir -p $(EVENT_SCAN) $(EVENT_DIR)
	$(LAUNCH) $(SHEAR) --in $(EVENT_SOURCE_$(SCENE)) --out $(EVENT_SCAN)/end.h5 --duration 40 \
	  --series $(EVENT_SCAN)/series.h5 --output.stick_fraction 0.7
	$(PYTHON) pipelines/select_events.py $(EVENT_SCAN)/series.h5 $(EVENT_SCAN)/end.stick*.h5 --out $(EVENT_DIR)
