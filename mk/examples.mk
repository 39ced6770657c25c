# Examples: a controller loop, use from C++ and an OpenMP sweep. `make examples` builds and runs both (each exits
# non-zero on a failure: the C++ one if a solve fails, the sweep if a parallel result differs from the serial one).
CXX ?= c++
OMPFLAGS ?= -fopenmp

.PHONY: examples
examples: $(BUILD)/controller $(BUILD)/cpp_example $(BUILD)/openmp_sweep
	./$(BUILD)/controller
	./$(BUILD)/cpp_example
	OMP_NUM_THREADS=$${OMP_NUM_THREADS:-4} ./$(BUILD)/openmp_sweep

$(BUILD)/cpp_example: examples/cpp_example.cpp vibrobed.h | $(BUILD)
	$(CXX) -std=c++11 -Wall -Wextra -pedantic -Werror $(CFLAGS) -I. -o $@ examples/cpp_example.cpp -lm

$(BUILD)/openmp_sweep: examples/openmp_sweep.c vibrobed.h | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) $(OMPFLAGS) -I. -o $@ examples/openmp_sweep.c -lm

$(BUILD)/controller: examples/controller.c vibrobed.h | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -I. -o $@ examples/controller.c -lm
