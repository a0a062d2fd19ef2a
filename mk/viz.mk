# Looking at a state: ParaView (headless) and MDAnalysis open a small sheared checkpoint and its
# contact network. Own targets, not part of `make test`: Debian's paraview and python3-paraview
# alone install about 540 MB, before their dependencies.
VIZ_RUN      := runs/check-viz
# pvpython is in python3-paraview, which paraview only recommends.
VIZ_PACKAGES := paraview python3-paraview xvfb
MDA_PACKAGES := python3-mdanalysis
# Debian's ParaView renders through X only (no EGL or OSMesa build), so even offscreen
# rendering needs an X server: a private Xvfb (tests/paraview/headless.sh).
PVPYTHON     := bash tests/paraview/headless.sh pvpython --force-offscreen-rendering

.PHONY: check-paraview check-mdanalysis viz-deps mda-deps

viz-deps:
	$(call install_missing,$(VIZ_PACKAGES))
mda-deps:
	$(call install_missing,$(MDA_PACKAGES))

# The tiny preset, packed and sheared briefly so that friction and velocities are non-zero.
$(VIZ_RUN)/packed.h5: bin/pack data/scenes/tiny.ini
	@mkdir -p $(VIZ_RUN)
	bin/pack --config data/scenes/tiny.ini --seed 1 --out $@ -q
$(VIZ_RUN)/sheared.h5: $(VIZ_RUN)/packed.h5 bin/shear
	bin/shear --in $< --out $@ --duration 0.3 -q
$(VIZ_RUN)/network.h5: $(VIZ_RUN)/sheared.h5 bin/analyze-contacts
	bin/analyze-contacts --in $< --network $@

check-paraview: viz-deps $(VIZ_RUN)/network.h5 tests/paraview/check_xdmf.py tests/paraview/headless.sh
	$(PVPYTHON) tests/paraview/check_xdmf.py $(VIZ_RUN)/sheared.xdmf --network $(VIZ_RUN)/network.xdmf \
	  --png $(VIZ_RUN)/spheres.png --network-png $(VIZ_RUN)/chains.png

check-mdanalysis: mda-deps $(VIZ_RUN)/sheared.h5 examples/mdanalysis_open.py
	$(PYTHON) examples/mdanalysis_open.py $(VIZ_RUN)/sheared.h5

# Fig. 1, the model itself: the prepared quick state rendered with pvpython (headless), the three
# parts in three colours. Its own target, not part of `make test` (it installs ParaView).
# The prepared state ships without an XDMF sidecar; shear writes one beside every checkpoint it
# writes, and --duration 0 makes it write the loaded state unchanged (no step taken).
FIG1_RUN     := runs/fig1
FIG1_DIR     := runs/quick/figures
.PHONY: fig1
fig1: $(FIG1_DIR)/fig1.png $(FIG1_DIR)/fig1.pdf
$(FIG1_RUN)/state.h5: $(PREPARED) | bin/shear
	@mkdir -p $(@D)
	bin/shear --in $< --out $@ --duration 0 -q
# The PDF wraps the PNG (pipelines/png_to_pdf.py says why not ParaView's own PDF export).
$(FIG1_DIR)/fig1.png: $(FIG1_RUN)/state.h5 pipelines/render_model.py tests/paraview/headless.sh | viz-deps
	@mkdir -p $(@D)
	$(PVPYTHON) pipelines/render_model.py $(FIG1_RUN)/state.xdmf --png $@
$(FIG1_DIR)/fig1.pdf: $(FIG1_DIR)/fig1.png pipelines/png_to_pdf.py
	$(PYTHON) pipelines/png_to_pdf.py $< $@ --title "Fig. 1: 3D DEM model, driving block, gouge layer, substrate block"
