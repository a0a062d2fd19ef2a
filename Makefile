# gouge-dem: build, test and figure targets. `make help` lists them.
SHELL := /bin/bash
# A recipe's pipe fails when any of its commands fails (clock-advance ... | tee must not pass a
# failed table on as made).
.SHELLFLAGS := -o pipefail -c
.DEFAULT_GOAL := all

CXX      ?= g++
OPT      ?= -O3 -march=native -ffp-contract=off
SAN      ?=
VERSION  := $(shell git describe --always --dirty --tags 2>/dev/null || echo unknown)
HDF5_INC := /usr/include/hdf5/serial
HDF5_LIB := /usr/lib/x86_64-linux-gnu/hdf5/serial
BUILD    := build$(if $(SAN),-san)
CXXFLAGS := -std=c++17 $(OPT) -g -fopenmp -Wall -Wextra -Wno-unknown-pragmas -Ilib -isystem /usr/include/eigen3 \
            -isystem $(HDF5_INC) -MMD -MP $(if $(SAN),-fsanitize=$(SAN) -fno-omit-frame-pointer)
LDFLAGS  := -fopenmp -L$(HDF5_LIB) $(if $(SAN),-fsanitize=$(SAN))
LDLIBS   := -lhdf5 -lboost_program_options

LIB_SRC  := $(shell find lib -name '*.cpp' | sort)
LIB_OBJ  := $(LIB_SRC:%.cpp=$(BUILD)/%.o)
TOOLS    := $(patsubst tools/%.cpp,%,$(wildcard tools/*.cpp))
BINDIR   := bin$(if $(SAN),-san)
BINS     := $(TOOLS:%=$(BINDIR)/%)
TEST_SRC := $(wildcard tests/*.cpp)
TEST_OBJ := $(TEST_SRC:%.cpp=$(BUILD)/%.o)
PYTHON   := /usr/bin/python3

include mk/deps.mk
include pipelines/quick.mk
include pipelines/triggering.mk
include pipelines/fig2.mk
include mk/viz.mk
include mk/fuzz.mk
include mk/accuracy.mk
include mk/slurm.mk
include mk/crosscheck.mk

.PHONY: all test help clean deps bench stress bench-regularity
bench: all
	bash bench/run_all.sh
bench-regularity: all
	bash bench/regularity/run.sh
stress: all
	bash bench/stress.sh

all: deps $(BINS)

help:
	@echo "make            build bin/ (pack, shear, perturb, probe-modulus, analyze-contacts, clock-advance, inspect; installs missing Debian packages when run as root)"
	@echo "make test       build and run the test suite (SAN=address,undefined for sanitizers)"
	@echo "make demo       shear the prepared quick scene for DEMO_TIME (13) t0 and plot mu(t) to runs/demo/mu.png"
	@echo "make prepare    regenerate data/prepared/ from pack (compact, run-in, steady shear)"
	@echo "make fig2       Fig. 2: mu, G, CN and contacts through the vibration for one event; runs/quick/figures/fig2[a-f]"
	@echo "make figures    every figure target (fig1 fig2 fig3a fig3b figS-vibration figS-directions figS-stick-fraction)"
	@echo "make fig3a      Fig. 3a: clock advance against strain for three events (1000 Hz, Y); runs/quick/figures/ (SCENE=paper for the paper preset)"
	@echo "make fig3b      Fig. 3b: one event at 250..2000 Hz, inset threshold strain against frequency"
	@echo "make fig1       Fig. 1: the model (driving block, gouge, substrate) rendered from the prepared quick state with pvpython, headless; runs/quick/figures/fig1.{png,pdf} (installs paraview)"
	@echo "make figS-vibration  one event vibrated along X, Y, Z and for 0.05, 0.1, 0.2 t0"
	@echo "make figS-directions  X, Y and Z vibration for each event of fig3a (1000 Hz, 0.1 t0)"
	@echo "make figS-stick-fraction  event2 vibrated from 0.8 and 0.9 of its stick phase"
	@echo "make prepare-paper  the same from the paper preset (8,590 spheres) into runs/paper/ (about 47 min on one core; SHEAR_THREADS=2: 37 min)"
	@echo "make prepare-events  stick-phase checkpoints of the prepared state: data/prepared/events (LAUNCH='srun -n1 -c1' for Slurm)"
	@echo "make bench      throughput vs LAMMPS and LIGGGHTS (installs them), 1 and 2 threads"
	@echo "make check-paraview  open a tiny state and its force network in ParaView (headless); not in make test (installs paraview)"
	@echo "make check-mdanalysis  open the same state with MDAnalysis' own H5MD reader (installs python3-mdanalysis)"
	@echo "make bench-accuracy  run time against error for dt = 1/5..1/80 of the critical step (and neighbour skins); runs/accuracy/, docs/accuracy.md"
	@echo "make bench-crosscheck  physics against LAMMPS (impacts, the dense shear scene) and ESyS-Particle (oblique impacts), about 5 min; docs/crosscheck.md (installs them)"
	@echo "make bench-regularity  stick-slip regularity of the quick preset under parameter and scene variants (~1.5 h); runs/regularity/, docs/calibration.md"
	@echo "make check-slurm  reduced fig3a on a private one-node Slurm cluster (srun) and without it; tables must match; not in make test (installs slurm-wlm, munge)"
	@echo "make stress     stability stress test (dt, stiffness, overlaps, shock, tiny radii); table as in docs/stability.md"
	@echo "make fuzz       libFuzzer runs of the checkpoint reader and the config parser, FUZZ_TIME (60) s each (clang, build-fuzz/)"
	@echo "make clean      remove build products"
	@echo "make help       this list"

# Objects depend on the compiler flags too: mixing Eigen code built for different vector
# widths breaks alignment assumptions.
FLAGS_STAMP := $(BUILD)/.flags-$(shell echo '$(CXX) $(CXXFLAGS)' | md5sum | cut -c1-12)
$(FLAGS_STAMP):
	@mkdir -p $(BUILD) && rm -f $(BUILD)/.flags-* && touch $@

$(BUILD)/%.o: %.cpp $(FLAGS_STAMP) | deps
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -c $< -o $@

# The version (git describe) reaches only provenance.o, through a stamp that changes with it,
# so a commit does not rebuild everything.
VERSION_STAMP := $(BUILD)/.version-$(shell echo '$(VERSION)' | md5sum | cut -c1-12)
$(VERSION_STAMP):
	@mkdir -p $(BUILD) && rm -f $(BUILD)/.version-* && touch $@
$(BUILD)/lib/io/provenance.o: $(VERSION_STAMP)
$(BUILD)/lib/io/provenance.o: CXXFLAGS += -DGOUGE_VERSION='"$(VERSION)"'

$(BUILD)/libgouge.a: $(LIB_OBJ)
	ar rcs $@ $^

# Linked under a temporary name and renamed: a sweep running the tool while it is rebuilt
# starts either the old or the new binary, never a half-written one ("Permission denied").
$(BINDIR)/%: $(BUILD)/tools/%.o $(BUILD)/libgouge.a
	@mkdir -p $(BINDIR)
	$(CXX) $(LDFLAGS) $^ -o $@.part-$$$$ $(LDLIBS) && mv -f $@.part-$$$$ $@

$(BUILD)/unit_tests: $(TEST_OBJ) $(BUILD)/libgouge.a
	$(CXX) $(LDFLAGS) $^ -o $@ $(LDLIBS) -lgtest -lgtest_main -pthread

test: deps $(BINS) $(BUILD)/unit_tests
	@start=$$(date +%s); \
	$(BUILD)/unit_tests --gtest_brief=1 && \
	BIN=$(BINDIR) $(SHELL) tests/cli/run_all.sh && \
	echo "make test: all passed in $$(( $$(date +%s) - start )) s"

clean:
	rm -rf build build-san bin bin-san

-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(TOOLS:%=$(BUILD)/tools/%.d)
# Keep the tools' objects (built through a pattern rule, so otherwise intermediate). A bare
# .SECONDARY: would make every target intermediate, and a missing version or flags stamp
# would then not rebuild what depends on it.
.SECONDARY: $(TOOLS:%=$(BUILD)/tools/%.o)
