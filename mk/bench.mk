# make bench: microbenchmarks, work-precision of vb_solve, and the GSL peer side by side, in one process
# (bench/README.md). Writes tables to stdout and CSV + the picture into $(BUILD)/bench/. Not part of test/CI.
BENCH_DIR  := $(BUILD)/bench
BENCH_SRCS := $(wildcard bench/*.c)
BENCH_LIBS := -lgsl -lgslcblas -lm

.PHONY: bench bench-quick bench-figure bench-fair bench-refusals bench-warm

$(BENCH_DIR):
	mkdir -p $(BENCH_DIR)

$(BENCH_DIR)/bench: $(BENCH_SRCS) bench/bench.h vibrobed.h | $(BENCH_DIR)
	$(CC) $(WARN) -O2 -I. -Ibench -o $@ $(BENCH_SRCS) $(BENCH_LIBS)

# the picture from the data of the last run (skipped with a message when gnuplot is missing)
bench-figure:
	@if [ ! -f $(BENCH_DIR)/workprecision.gp ]; then echo "bench-figure: run make bench first"; \
	elif command -v gnuplot >/dev/null 2>&1; then \
	  if gnuplot $(BENCH_DIR)/workprecision.gp; then echo "picture: $(BENCH_DIR)/workprecision.png"; \
	  else echo "bench-figure: gnuplot failed, picture skipped"; fi; \
	else echo "bench-figure: gnuplot not installed, picture skipped"; fi

bench:
	@sh bench/ensure-deps.sh "$(CC)"
	@$(MAKE) --no-print-directory $(BENCH_DIR)/bench
	./$(BENCH_DIR)/bench $(BENCH_DIR)
	@$(MAKE) --no-print-directory bench-figure

# a fast smoke run (10 ms per point instead of 50, fewer micro batches)
bench-quick:
	@sh bench/ensure-deps.sh "$(CC)"
	@$(MAKE) --no-print-directory $(BENCH_DIR)/bench
	./$(BENCH_DIR)/bench $(BENCH_DIR) --quick
	@$(MAKE) --no-print-directory bench-figure

# the fair peer alone (bench/fair_peer.c: GSL on vibrobed's own shot system, at equal error; a few seconds)
bench-fair:
	@sh bench/ensure-deps.sh "$(CC)"
	@$(MAKE) --no-print-directory $(BENCH_DIR)/bench
	./$(BENCH_DIR)/bench $(BENCH_DIR) --fair

# refusals alone: what a too_dense verdict costs beside the solve just below the capacity (a second)
bench-refusals:
	@sh bench/ensure-deps.sh "$(CC)"
	@$(MAKE) --no-print-directory $(BENCH_DIR)/bench
	./$(BENCH_DIR)/bench $(BENCH_DIR) --refusals

# the warm path (a controller drifting in V*) and the hot open cells alone (a few seconds)
bench-warm:
	@sh bench/ensure-deps.sh "$(CC)"
	@$(MAKE) --no-print-directory $(BENCH_DIR)/bench
	./$(BENCH_DIR)/bench $(BENCH_DIR) --warm
