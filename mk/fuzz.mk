# Fuzzing: libFuzzer targets over the solve API (fuzz/fuzz_solve.c) and the CLI's argument parser
# (fuzz/fuzz_cli.c, linking the units of cli/ built with -Dmain=vibrobed_cli_main), under ASan and UBSan.
# Needs clang and its fuzzer runtime (Debian: apt-get install clang libclang-rt-14-dev).
#
#   make fuzz        FUZZ_SOLVE_RUNS (1e6) executions of fuzz_solve, then FUZZ_CLI_RUNS (1e5) of fuzz_cli,
#                    each in FUZZ_JOBS (2) parallel processes (libFuzzer -fork); stops at the first finding
#   make fuzz-short  the CI-sized run, the same on every run: one process per target, libFuzzer's -seed=FUZZ_SEED (1),
#                    a fixed number of executions (FUZZ_SHORT_SOLVE_RUNS 12000, FUZZ_SHORT_CLI_RUNS 20000: about 20 s
#                    each on a 2-core AMD EPYC, 40-50 s in all), starting from the seed corpus kept in the repository
#                    (fuzz/corpus/<target>, written by fuzz/corpus/make_seeds.py), copied to a scratch directory
#                    ($(BUILD)/fuzz/corpus-short/<target>, emptied first). No wall-clock limit: how much is fuzzed
#                    does not depend on the machine's speed or load (under load it takes longer), and FUZZ_TIMEOUT
#                    per input is far beyond any input's cost. Runs are not bit-identical (the CLI prints its own
#                    timings, which feed libFuzzer's coverage), but seeds 1-5 all pass. Try others with FUZZ_SEED=n.
#
# `make fuzz` corpora persist in $(BUILD)/fuzz/corpus/<target>, seeded from fuzz/corpus/<target>. Findings (crash-*,
# timeout-*, oom-*; slow-unit-* are kept but are not findings: a bed near its capacity may take the solver's whole
# work budget) land in $(BUILD)/fuzz/artifacts/<target>/ (emptied at the start of each run) and fail the target. Reproduce one with ./$(BUILD)/fuzz/<target> <file>
# (FUZZ_VERBOSE=1 prints fuzz_solve's parameters before each solve). Add FUZZ_ARGS=-ignore_crashes=1 to
# keep going past findings and collect them all.
FUZZ_CC            ?= clang
FUZZ_SAN           := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_CFLAGS        := -std=c99 -Wall -Wextra -pedantic -O1 -g -I.
FUZZ_SOLVE_RUNS    ?= 1000000
FUZZ_CLI_RUNS      ?= 100000
FUZZ_JOBS          ?= 2
FUZZ_SEED          ?= 1
FUZZ_SHORT_SOLVE_RUNS ?= 12000
FUZZ_SHORT_CLI_RUNS   ?= 20000
FUZZ_TIMEOUT       ?= 30
FUZZ_ARGS          ?=
FUZZ_DIR           := $(BUILD)/fuzz

.PHONY: fuzz fuzz-short fuzz-build

$(FUZZ_DIR):
	mkdir -p $(FUZZ_DIR)

$(FUZZ_DIR)/fuzz_solve: fuzz/fuzz_solve.c vibrobed.h | $(FUZZ_DIR)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(FUZZ_SAN) -o $@ fuzz/fuzz_solve.c -lm

# every unit of the CLI with the same flags (only cli/main.c names main: it becomes vibrobed_cli_main)
FUZZ_CLI_OBJS := $(patsubst cli/%.c,$(FUZZ_DIR)/cli/%.o,$(CLI_SRCS))

$(FUZZ_DIR)/cli/%.o: cli/%.c $(CLI_HDRS) vibrobed.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link $(FUZZ_SAN) -Dmain=vibrobed_cli_main -c -o $@ $<

$(FUZZ_DIR)/fuzz_cli: fuzz/fuzz_cli.c $(FUZZ_CLI_OBJS) | $(FUZZ_DIR)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(FUZZ_SAN) -o $@ fuzz/fuzz_cli.c $(FUZZ_CLI_OBJS) -lm

fuzz-build: $(FUZZ_DIR)/fuzz_solve $(FUZZ_DIR)/fuzz_cli

# $(call fuzz_run,target,libFuzzer limits,corpus directory): run one target with its corpus and artifact
# directories, then fail if it left a finding. Prints the executions and wall time.
define fuzz_run
	@mkdir -p $(3) $(FUZZ_DIR)/artifacts/$(1)
	@rm -f $(FUZZ_DIR)/artifacts/$(1)/*
	@echo "== fuzz $(1): $(2)"
	@start=$$(date +%s); rc=0; \
	./$(FUZZ_DIR)/$(1) $(2) -timeout=$(FUZZ_TIMEOUT) -print_final_stats=1 $(FUZZ_ARGS) \
	  -artifact_prefix=$(FUZZ_DIR)/artifacts/$(1)/ $(3) > $(FUZZ_DIR)/$(1).log 2>&1 || rc=$$?; \
	end=$$(date +%s); \
	runs=$$(grep -aoE '^#[0-9]+' $(FUZZ_DIR)/$(1).log | tail -1 | tr -d '#'); \
	echo "   $(1): $${runs:-?} executions in $$((end - start)) s, exit $$rc (log: $(FUZZ_DIR)/$(1).log)"; \
	found=$$(ls $(FUZZ_DIR)/artifacts/$(1) | grep -v '^slow-unit-' | wc -l); \
	if [ "$$found" -ne 0 ]; then echo "   $(1): $$found finding(s) in $(FUZZ_DIR)/artifacts/$(1)/"; \
	  grep -a -m3 -A3 'invariant failed\|runtime error\|ERROR: AddressSanitizer\|ERROR: libFuzzer' $(FUZZ_DIR)/$(1).log; exit 1; fi; \
	if [ $$rc -ne 0 ]; then tail -20 $(FUZZ_DIR)/$(1).log; exit $$rc; fi
endef

fuzz: fuzz-build
	@for t in fuzz_solve fuzz_cli; do mkdir -p $(FUZZ_DIR)/corpus/$$t && cp -n fuzz/corpus/$$t/* $(FUZZ_DIR)/corpus/$$t/; done
	$(call fuzz_run,fuzz_solve,-fork=$(FUZZ_JOBS) -runs=$(FUZZ_SOLVE_RUNS),$(FUZZ_DIR)/corpus/fuzz_solve)
	$(call fuzz_run,fuzz_cli,-fork=$(FUZZ_JOBS) -runs=$(FUZZ_CLI_RUNS),$(FUZZ_DIR)/corpus/fuzz_cli)

# CI: both targets even if the first finds something; fails if either did.
fuzz-short: fuzz-build
	@rc=0; \
	$(MAKE) --no-print-directory fuzz-short-solve || rc=1; \
	$(MAKE) --no-print-directory fuzz-short-cli || rc=1; \
	exit $$rc

.PHONY: fuzz-short-solve fuzz-short-cli
# the repository's seeds each time, so the run does not depend on what `make fuzz` has collected
fuzz-short-solve: $(FUZZ_DIR)/fuzz_solve
	@rm -rf $(FUZZ_DIR)/corpus-short/fuzz_solve && mkdir -p $(FUZZ_DIR)/corpus-short/fuzz_solve
	@cp fuzz/corpus/fuzz_solve/* $(FUZZ_DIR)/corpus-short/fuzz_solve/
	$(call fuzz_run,fuzz_solve,-seed=$(FUZZ_SEED) -runs=$(FUZZ_SHORT_SOLVE_RUNS),$(FUZZ_DIR)/corpus-short/fuzz_solve)

fuzz-short-cli: $(FUZZ_DIR)/fuzz_cli
	@rm -rf $(FUZZ_DIR)/corpus-short/fuzz_cli && mkdir -p $(FUZZ_DIR)/corpus-short/fuzz_cli
	@cp fuzz/corpus/fuzz_cli/* $(FUZZ_DIR)/corpus-short/fuzz_cli/
	$(call fuzz_run,fuzz_cli,-seed=$(FUZZ_SEED) -runs=$(FUZZ_SHORT_CLI_RUNS),$(FUZZ_DIR)/corpus-short/fuzz_cli)
