# The paper's Figures 1-8, Table 2 and the regime map: `make figures` writes CSV data, PNGs, table2.md and knudsen.md into
# $(BUILD)/figures from build/vibrobed (examples/figures/paper_figures.sh; gnuplot scripts beside it) and copies
# the PNGs and tables into docs/figures (what README and docs/figures.md show). Installs gnuplot-nox with apt-get
# if gnuplot is missing. `make plot-profile ARGS="--V 1.5"` draws one bed of one's own (examples/figures/profile.gp).
FIG_DIR := $(BUILD)/figures

.PHONY: figures figures-paper figures-docs figure1 regime-map plot-profile
figures: figures-docs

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

# The regime map: where the model applies in the plane of base frequency and amplitude (docs/model.md, 11).
$(FIG_DIR)/regime_map: examples/figures/regime_map.c vibrobed.h
	@mkdir -p $(FIG_DIR)
	$(CC) $(WARN) -O2 -I. -o $@ examples/figures/regime_map.c -lm

regime-map: $(FIG_DIR)/regime_map
	@command -v gnuplot >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q gnuplot-nox; }
	cd $(FIG_DIR) && ./regime_map > regime_map.csv && gnuplot $(CURDIR)/examples/figures/regime_map.gp
	@echo "regime-map: $(FIG_DIR)/regime_map.csv, $(FIG_DIR)/regime_map.png"

figures-paper: $(BUILD)/vibrobed
	@command -v gnuplot >/dev/null 2>&1 || { \
	  echo "figures: installing gnuplot-nox"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q gnuplot-nox; }
	VB=./$(BUILD)/vibrobed OUT=$(FIG_DIR) ./examples/figures/paper_figures.sh

figures-docs: figures-paper figure1 regime-map
	mkdir -p docs/figures
	# the paper's pictures only: plot-profile's profile.png in the same directory is someone's own bed
	cp $(FIG_DIR)/fig*.png $(FIG_DIR)/ztop.png $(FIG_DIR)/regime_map.png $(FIG_DIR)/table2.md $(FIG_DIR)/knudsen.md docs/figures/

# One's own bed: `make plot-profile ARGS="--V 1.5 --N 500"` -> $(FIG_DIR)/profile.csv and profile.png.
# GNUPLOT_VARS passes options to profile.gp, e.g. GNUPLOT_VARS="logeta=1; zmax=40".
plot-profile: $(BUILD)/vibrobed
	@command -v gnuplot >/dev/null 2>&1 || { echo "plot-profile: needs gnuplot (apt-get install gnuplot-nox)" >&2; exit 1; }
	@mkdir -p $(FIG_DIR)
	./$(BUILD)/vibrobed profile $(ARGS) > $(FIG_DIR)/profile.csv
	gnuplot -e "in='$(FIG_DIR)/profile.csv'; out='$(FIG_DIR)/profile.png'; $(GNUPLOT_VARS)" examples/figures/profile.gp
	@echo "plot-profile: $(FIG_DIR)/profile.csv, $(FIG_DIR)/profile.png"
