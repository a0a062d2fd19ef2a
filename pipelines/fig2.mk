# Inside the layer (the paper's Fig. 2): one event (FIG2_EVENT) vibrated at 1000 Hz in Y over a
# range of strains below and above its threshold (docs/triggering.md), plus its reference, each
# run writing full checkpoints ("frames") every FIG2_FRAME t0 for FIG2_WINDOW t0 from the
# vibration on. Contacts per frame come from analyze-contacts, the shear modulus G from
# probe-modulus on every FIG2_PROBE_STRIDE-th frame (each probe its own target, so make -j
# spreads them). A frame the run never reached (it stopped at its slip) is a probe target
# that records that and nothing else.
FIG2_EVENT        ?= $(FIG3B_EVENT)
FIG2_AMPLITUDES   ?= 2e-6 4e-6 5e-6 1e-5
FIG2_FRAME        ?= 0.01
FIG2_WINDOW       ?= 0.4
FIG2_PROBE_STRIDE ?= 5
FIG2_RUN          := $(TRIG_RUN)/$(FIG2_EVENT)/fig2
# Frame numbers probed: 0 (the start checkpoint itself, before the vibration), then every stride.
FIG2_PROBES       := $(shell awk 'BEGIN { for (k = 0; k <= $(FIG2_WINDOW) / $(FIG2_FRAME) + 1e-9; k += $(FIG2_PROBE_STRIDE)) print k }')
FIG2_CASES        := a0 $(addprefix a,$(FIG2_AMPLITUDES))
# The checkpoint's time, read when a recipe runs (not every time make parses this file).
stick_time = $$(/usr/bin/python3 -c "import h5py; print(float(h5py.File('$(1)', 'r')['gouge/stick'].attrs['time']))")

# A run's frames (aA-end.frameNNNNN.h5 and their sidecars) are taken by name by the rules below,
# so none may be left from an earlier run of another command (another FIG2_WINDOW, FIG2_FRAME,
# event or scene): the command is recorded in aA.cmd, and when it is not the one recorded (or
# none is) the family's frames and its rolling restart go before the run starts. The same command
# keeps them: it is an interrupted run, which --resume continues from its restart without writing
# again the frames before it.
$(FIG2_RUN)/a%.h5: $(EVENT_DIR)/$(FIG2_EVENT).h5 $(TRIG_RUN)/$(FIG2_EVENT)/modulus.h5 | bin/perturb
	@mkdir -p $(@D)
	t=$(call stick_time,$<) && \
	command="$(PERTURB) --in $< --modulus $(TRIG_RUN)/$(FIG2_EVENT)/modulus.h5 \
	  --amplitude $* --frequency 1000 --direction y --vibration.duration 0.1 \
	  --output.frame_every $(FIG2_FRAME) --output.frame_end $$(awk "BEGIN { print $$t + $(FIG2_WINDOW) + 0.001 }") \
	  --out $(@D)/a$*-end.h5 --series $@" && \
	if [ "$$(cat $(@D)/a$*.cmd 2>/dev/null)" != "$$command" ]; then \
	  rm -f $(@D)/a$*-end.frame[0-9]*.h5 $(@D)/a$*-end.frame[0-9]*.xdmf $(@D)/a$*-end.restart.h5 $(@D)/a$*-end.restart.xdmf && \
	  printf '%s\n' "$$command" > $(@D)/a$*.cmd.part && mv -f $(@D)/a$*.cmd.part $(@D)/a$*.cmd; fi && \
	$(LAUNCH) $$command > $(@D)/a$*.log

# Contact statistics of every frame the run wrote (the rule above leaves no other).
$(FIG2_RUN)/a%-contacts.csv: $(FIG2_RUN)/a%.h5 | bin/analyze-contacts
	frames=$$(ls $(FIG2_RUN)/a$*-end.frame[0-9]*.h5) && \
	  $(LAUNCH) bin/analyze-contacts -q --in $(EVENT_DIR)/$(FIG2_EVENT).h5 $$frames --out $@

# G at one frame: $(FIG2_RUN)/aA-G/NNNNN.csv. A frame the run did not write (it stopped at its
# slip) has none; nor has one on which the probe refuses its result (exit status 3: an
# unphysical K or G, a layer slipping through the relaxation), which is recorded, so that the
# figure shows every G the probe stands by. Any other failure of the probe stops make.
define fig2_probe_rule
$(FIG2_RUN)/$(1)-G/$(2).csv: $(FIG2_RUN)/$(1).h5 | bin/probe-modulus
	@mkdir -p $$(@D)
	f=$(if $(filter 0,$(2)),$(EVENT_DIR)/$(FIG2_EVENT).h5,$(FIG2_RUN)/$(1)-end.frame$$$$(printf %05d $(2)).h5); \
	if [ ! -e $$$$f ]; then echo "# no frame $(2): the run stopped at its slip before it" > $$@; \
	else status=0; $$(LAUNCH) bin/probe-modulus -q --in $$$$f --out $$(@D)/$(2).h5 --csv $$@ 2> $$@.err || status=$$$$?; \
	  cat $$@.err >&2; \
	  if [ $$$$status = 3 ]; then \
	    { echo "# frame $(2): the probe refused its result:"; sed 's/^/# /' $$@.err; } > $$@.part && mv $$@.part $$@ || \
	      { rm -f $$@.err $$@.part; exit 1; }; fi; \
	  rm -f $$@.err; [ $$$$status = 0 ] || [ $$$$status = 3 ]; fi
endef
$(foreach c,$(FIG2_CASES),$(foreach k,$(FIG2_PROBES),$(eval $(call fig2_probe_rule,$(c),$(k)))))

FIG2_INPUTS := $(foreach c,$(FIG2_CASES),$(FIG2_RUN)/$(c).h5 $(FIG2_RUN)/$(c)-contacts.csv \
                 $(foreach k,$(FIG2_PROBES),$(FIG2_RUN)/$(c)-G/$(k).csv))
$(FIG_DIR)/fig2a.png: $(FIG2_INPUTS) pipelines/plot_fig2.py
	@mkdir -p $(@D)
	$(PYTHON) pipelines/plot_fig2.py --run $(FIG2_RUN) --cases $(FIG2_CASES) --probes $(FIG2_PROBES) --out $(FIG_DIR)

.PHONY: fig2 figures
fig2: $(FIG_DIR)/fig2a.png
figures: fig1 fig2 fig3a fig3b figS-vibration figS-directions figS-stick-fraction
