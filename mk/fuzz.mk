# make fuzz: libFuzzer targets for the checkpoint reader and the configuration front end
# (fuzz/*.cpp), built with clang under AddressSanitizer and UndefinedBehaviorSanitizer into
# build-fuzz/, each run FUZZ_TIME seconds in one process. docs/fuzzing.md tells the results.
FUZZ_PACKAGES := clang libclang-rt-14-dev libomp-14-dev
FUZZ_TIME     ?= 60
FUZZ_CXX      ?= clang++
FUZZ_BUILD    := build-fuzz
FUZZ_NAMES    := checkpoint config
# UBSan must abort (not print and go on) for libFuzzer to keep the input as a crash.
FUZZ_SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CXXFLAGS := -std=c++17 -g -O1 $(FUZZ_SAN) -fopenmp -Wall -Wextra -Wno-unknown-pragmas -I. -Ilib \
                 -isystem /usr/include/eigen3 -isystem $(HDF5_INC) -MMD -MP
FUZZ_LIB_OBJ  := $(LIB_SRC:%.cpp=$(FUZZ_BUILD)/%.o)
FUZZ_BINS     := $(FUZZ_NAMES:%=$(FUZZ_BUILD)/fuzz_%)
FUZZ_SEEDS    := $(FUZZ_BUILD)/seed-checkpoint/.done $(FUZZ_BUILD)/seed-config/.done

.PHONY: fuzz fuzz-build fuzz-deps
fuzz: fuzz-build $(FUZZ_SEEDS)
	@status=0; for name in $(FUZZ_NAMES); do \
	  FUZZ_TIME=$(FUZZ_TIME) bash fuzz/run.sh $(FUZZ_BUILD) $$name || status=1; \
	done; exit $$status

fuzz-build: fuzz-deps $(FUZZ_BINS)

# Like mk/deps.mk, for the fuzzing toolchain only: installs as root, otherwise prints the line.
fuzz-deps: $(FUZZ_BUILD)/.deps-ok
$(FUZZ_BUILD)/.deps-ok: mk/fuzz.mk
	$(call install_missing,$(FUZZ_PACKAGES))
	@mkdir -p $(FUZZ_BUILD) && touch $@

# Library objects of their own (clang, sanitizers, coverage for libFuzzer), rebuilt when the
# flags change, as in the Makefile.
FUZZ_STAMP := $(FUZZ_BUILD)/.flags-$(shell echo '$(FUZZ_CXX) $(FUZZ_CXXFLAGS)' | md5sum | cut -c1-12)
$(FUZZ_STAMP):
	@mkdir -p $(FUZZ_BUILD) && rm -f $(FUZZ_BUILD)/.flags-* && touch $@

$(FUZZ_BUILD)/lib/%.o: lib/%.cpp $(FUZZ_STAMP) | fuzz-deps
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/fuzz/%.o: fuzz/%.cpp $(FUZZ_STAMP) | fuzz-deps
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/libgouge.a: $(FUZZ_LIB_OBJ)
	ar rcs $@ $^

$(FUZZ_BUILD)/fuzz_%: $(FUZZ_BUILD)/fuzz/fuzz_%.o $(FUZZ_BUILD)/libgouge.a
	$(FUZZ_CXX) -fsanitize=fuzzer $(FUZZ_SAN) -fopenmp $^ -o $@ -L$(HDF5_LIB) $(LDLIBS)

# Seed corpora. Checkpoints are made here, not committed: two h5py example scenes, the engine's
# rewrite of one, and tiny.ini shrunk to a 3 x 3 cell of 12 gouge spheres (packed, then
# sheared briefly so that /gouge/drive is present), all under 80 kB.
$(FUZZ_BUILD)/seed-checkpoint/.done: $(BINDIR)/pack $(BINDIR)/shear examples/two_sphere_scene.py \
                                     examples/bonded_pack_scene.py data/scenes/tiny.ini
	@rm -rf $(dir $@) && mkdir -p $(dir $@)
	cd $(dir $@) && \
	$(PYTHON) ../../examples/two_sphere_scene.py --out two_spheres.h5 >/dev/null && \
	$(PYTHON) ../../examples/bonded_pack_scene.py --out bonded_pack.h5 --layers 2 >/dev/null && \
	../../$(BINDIR)/shear -q --in two_spheres.h5 --out two_spheres_after.h5 --duration 0.1 >/dev/null && \
	../../$(BINDIR)/pack -q --config ../../data/scenes/tiny.ini --scene.lx 3 --scene.lz 3 \
	  --scene.gouge_particles 12 --out mini_packed.h5 >/dev/null && \
	../../$(BINDIR)/shear -q --in mini_packed.h5 --out mini_sheared.h5 --duration 0.01 >/dev/null && \
	rm -f *.xdmf
	@touch $@

# INI seeds: the scene presets. Dictionary: every option, section and key name the tools know
# (boost parses them, uninstrumented, so libFuzzer cannot learn them from comparisons).
$(FUZZ_BUILD)/seed-config/.done: $(wildcard data/scenes/*.ini) $(BINS)
	@rm -rf $(dir $@) && mkdir -p $(dir $@)
	cp data/scenes/*.ini $(dir $@)
	@for t in $(BINS); do $$t --help; done | grep -o -- '--[a-z_.-]*[a-z]' | sort -u | \
	  awk -F. '{ print "\"" $$0 "\""; if (NF == 2) { sub(/^--/, "", $$1); print "\"[" $$1 "]\""; print "\"" $$2 "\"" } }' | \
	  sort -u >$(FUZZ_BUILD)/config.dict
	@touch $@

-include $(FUZZ_LIB_OBJ:.o=.d) $(FUZZ_NAMES:%=$(FUZZ_BUILD)/fuzz/fuzz_%.d)
