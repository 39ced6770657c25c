# The Python module (python/): `make python` builds build/python/vibrobed*.so from vibrobed.h with the
# interpreter's own headers (Debian: python3-dev); `make python-test` runs python/tests with it. `make test`
# runs them too when Python.h is there, and says it skipped them when it is not.
PYTHON     ?= python3
PY_INCLUDE := $(shell $(PYTHON) -c "import sysconfig; print(sysconfig.get_paths()['include'])" 2>/dev/null)
PY_SUFFIX  := $(shell $(PYTHON) -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX') or '.so')" 2>/dev/null)
PY_MODULE  := $(BUILD)/python/vibrobed$(PY_SUFFIX)
# our code is held to -Wall -Wextra -Werror; Python's own headers are included as system headers
PY_CFLAGS  := -std=c99 -Wall -Wextra -Werror -O2 -fPIC -fvisibility=hidden -I. -isystem $(PY_INCLUDE)

.PHONY: python python-test python-test-if-possible python-install-test
python: $(PY_MODULE)

$(PY_MODULE): python/vibrobed_module.c cli/lammps.c cli/lammps.h cli/suggest.c cli/suggest.h cli/fitnote.c cli/fitnote.h vibrobed.h mk/python.mk
	@test -f "$(PY_INCLUDE)/Python.h" || { echo "make python: no Python.h for $(PYTHON) (Debian: apt-get install python3-dev)"; exit 1; }
	@mkdir -p $(BUILD)/python
	$(CC) $(PY_CFLAGS) $(CFLAGS) -Icli -shared -o $@ python/vibrobed_module.c cli/lammps.c cli/suggest.c cli/fitnote.c -lm

python-test: $(PY_MODULE) $(BUILD)/vibrobed
	VB_CLI=$(abspath $(BUILD))/vibrobed PYTHONPATH=$(abspath $(BUILD))/python $(PYTHON) -m unittest discover -s python/tests -t python/tests

python-test-if-possible:
	@if [ -n "$(PY_INCLUDE)" ] && [ -f "$(PY_INCLUDE)/Python.h" ]; then \
	  $(MAKE) --no-print-directory python-test; \
	else echo "python: skipped, no Python.h for $(PYTHON) (Debian: python3-dev)"; fi

# pip install ./python into a throw-away virtual environment (offline: the backend needs no downloads), then
# the tests against the installed module
python-install-test: $(BUILD)/vibrobed
	@rm -rf $(BUILD)/python-venv
	$(PYTHON) -m venv $(BUILD)/python-venv
	$(BUILD)/python-venv/bin/python -m pip install --no-index --quiet ./python
	cd $(BUILD) && VB_CLI=$(abspath $(BUILD))/vibrobed python-venv/bin/python -m unittest discover -s $(CURDIR)/python/tests
