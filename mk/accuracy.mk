# make bench-accuracy: work-precision sweep over time.dt_fraction (and a few neighbor.skin
# values) on closed-form impacts, undamped packings and the quick preset; docs/accuracy.md.
ACC_RUN        := runs/accuracy
ACC_FRACTIONS  ?= 0.2 0.1 0.05 0.025 0.0125
ACC_QUICK_TIME ?= 1.0
ACC_DRIVER     := $(BUILD)/bench/accuracy/impact_and_drift

# The driver builds its scenes with the tests' helpers (tests/scene_builders.hpp).
$(BUILD)/bench/accuracy/impact_and_drift.o: CXXFLAGS += -Itests
$(ACC_DRIVER): $(BUILD)/bench/accuracy/impact_and_drift.o $(BUILD)/libgouge.a
	$(CXX) $(LDFLAGS) $^ -o $@ $(LDLIBS)

.PHONY: bench-accuracy
bench-accuracy: all $(ACC_DRIVER)
	@mkdir -p $(ACC_RUN)
	@start=$$(date +%s); \
	$(ACC_DRIVER) --fractions $$(echo $(ACC_FRACTIONS) | tr ' ' ,) \
	  --impact-csv $(ACC_RUN)/impact.csv --packing-csv $(ACC_RUN)/packing.csv && \
	OUT=$(ACC_RUN) FRACTIONS="$(ACC_FRACTIONS)" QUICK_TIME=$(ACC_QUICK_TIME) bash bench/accuracy/quick_runs.sh && \
	$(PYTHON) bench/accuracy/quick_events.py $(ACC_RUN) && \
	$(PYTHON) bench/accuracy/plot.py $(ACC_RUN) && \
	echo "make bench-accuracy: done in $$(( $$(date +%s) - start )) s"

-include $(BUILD)/bench/accuracy/impact_and_drift.d
