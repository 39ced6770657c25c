# The paper's Figures 2-8 and Table 2: `make figures` writes CSV data, PNGs, table2.md and knudsen.md
# into $(BUILD)/figures from build/vibrobed (examples/figures/paper_figures.sh; gnuplot scripts beside it).
# Installs gnuplot-nox with apt-get if gnuplot is missing. `make figures-docs` refreshes the copies in docs/figures.
FIG_DIR := $(BUILD)/figures

.PHONY: figures figures-paper figures-docs figure1
figures: figures-paper figure1

# The paper's Figure 1: I_e* against T* for Warr-Huntley, Richman and the exact sinusoidal base.
$(FIG_DIR)/figure1: examples/figures/figure1.c vibrobed.h
	@mkdir -p $(FIG_DIR)
	$(CC) $(WARN) -O2 -I. -o $@ examples/figures/figure1.c -lm

figure1: $(FIG_DIR)/figure1
	@command -v gnuplot >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q gnuplot-nox; }
	cd $(FIG_DIR) && ./figure1 > figure1.csv && gnuplot $(CURDIR)/examples/figures/figure1.gp
	@echo "figure1: $(FIG_DIR)/figure1.csv, $(FIG_DIR)/figure1.png"

figures-paper: $(BUILD)/vibrobed
	@command -v gnuplot >/dev/null 2>&1 || { \
	  echo "figures: installing gnuplot-nox"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q gnuplot-nox; }
	VB=./$(BUILD)/vibrobed OUT=$(FIG_DIR) ./examples/figures/paper_figures.sh

figures-docs: figures-paper figure1
	mkdir -p docs/figures
	cp $(FIG_DIR)/*.png $(FIG_DIR)/table2.md $(FIG_DIR)/knudsen.md docs/figures/
