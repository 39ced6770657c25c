# Validation against particle simulations (LAMMPS, Debian's `lammps`, binary lmp): validate/README.md.
#   make validate-smoke   one tiny, short bed through every stage, with plausibility checks, three short
#                         runs that must keep every atom, and the matrix's machinery on two tiny beds
#                         (validate/matrix_smoke.txt) (~20 s)
#   make validate         the three Table 1 beds and an e_w = 0.91 variant, 2 s settling + 32 s sampled each,
#                         statistics 0.2-0.3 % (58 min measured on one core); writes docs/validation/
#                         table1_dem.json, table1_profiles.csv, table1_blocking.csv, table1_profiles.png;
#                         then the validation matrix (make validate-matrix)
#   make validate-matrix  the matrix of validate/matrix_beds.txt (9 beds beyond Table 1 and 2 stiffer-spring
#                         checks); writes docs/validation/matrix.json, matrix_profiles.csv, matrix_profiles.png
#                         (60 min measured on 2 cores; make validate in all 85 min)
# Each LAMMPS run is one process at the lowest priority (LMP_RUN, default nice -n 19 lmp); the beds run in
# parallel, at most JOBS at a time (default nproc). A bed whose input is unchanged since a completed run is not
# run again (FORCE=1 reruns). SETTLE and SAMPLE (seconds of simulated time) override the full run's
# lengths (2 and 32); OVERLAP the largest overlap allowed at the design speeds (0.015 of d).
# The inputs are the CLI's own (vibrobed init --lammps-in). The smoke run also runs, for a few thousand steps
# each, a small-bead bed, a lidded bed and a bed on 2 MPI processes (mpirun, where installed), and fails if
# one loses an atom.
.PHONY: validate validate-smoke validate-matrix

validate-smoke: $(BUILD)/vibrobed
	VB=./$(BUILD)/vibrobed OUT=$(BUILD)/validation/smoke ./validate/run.sh smoke

validate: $(BUILD)/vibrobed
	VB=./$(BUILD)/vibrobed OUT=$(BUILD)/validation/full DOCS=docs/validation \
	  ./validate/run.sh full
	$(MAKE) validate-matrix

validate-matrix: $(BUILD)/vibrobed
	VB=./$(BUILD)/vibrobed OUT=$(BUILD)/validation/matrix DOCS=docs/validation \
	  ./validate/run.sh matrix
