# The paper's Figures 2-8 and Table 2 (issue 4): `make figures` writes CSV data, PNGs, table2.md and knudsen.md
# into $(BUILD)/figures from build/vibrobed (examples/figures/paper_figures.sh; gnuplot scripts beside it).
# Installs gnuplot-nox with apt-get if gnuplot is missing. `make figures-docs` refreshes the copies in docs/figures.
FIG_DIR := $(BUILD)/figures

.PHONY: figures figures-paper figures-docs
figures: figures-paper

figures-paper: $(BUILD)/vibrobed
	@command -v gnuplot >/dev/null 2>&1 || { \
	  echo "figures: installing gnuplot-nox"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q gnuplot-nox; }
	VB=./$(BUILD)/vibrobed OUT=$(FIG_DIR) ./examples/figures/paper_figures.sh

figures-docs: figures-paper
	mkdir -p docs/figures
	cp $(FIG_DIR)/*.png $(FIG_DIR)/table2.md $(FIG_DIR)/knudsen.md docs/figures/
