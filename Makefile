# The README's two commands: `make demo` and `make test`. Both install missing Debian
# packages, configure a Release build and build with -j2.
BUILD_DIR ?= build
SANITIZE_DIR ?= build-sanitize
JOBS ?= 2
DEMO_OUT ?= demo-out
CMAKE_FLAGS ?=
# Debian's interpreter: the one python3-numpy and pybind11-dev are built for.
PYTHON ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)

# Ninja for a new build directory when it is installed: it compiles every library's sources at
# once, where Make's generator builds one library target after the other. A build directory
# keeps the generator it was made with.
generator = $$(test -f $(1)/CMakeCache.txt || ! command -v ninja > /dev/null || echo -G Ninja)

.PHONY: all deps configure build test demo sanitize consumer bench clean

all: build

deps:
	@bash scripts/install-deps.sh test

# Everything: the libraries, the CLI, the tests, the benchmarks and the Python package.
configure: deps
	cmake -S . -B $(BUILD_DIR) $(call generator,$(BUILD_DIR)) -DCMAKE_BUILD_TYPE=Release -DFAULTNAV_BUILD_TESTS=ON -DFAULTNAV_BUILD_BENCHMARKS=ON -UFAULTNAV_BUILD_PYTHON \
	  $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure --no-tests=error -j$(JOBS)
	$(MAKE) --no-print-directory consumer

# Builds tests/consumer (every component, OMPL included) and tests/consumer_core (robot,
# collision and scene, no OMPL) and examples/library against an installed faultnav,
# and runs them from outside the tree: proves find_package and data_dir() work. Then imports the
# installed Python package from outside the tree (when it was built).
consumer:
	rm -rf $(BUILD_DIR)/stage $(BUILD_DIR)/consumer $(BUILD_DIR)/consumer_core $(BUILD_DIR)/example_library
	cmake --install $(BUILD_DIR) --prefix $(CURDIR)/$(BUILD_DIR)/stage > /dev/null
	for c in consumer consumer_core; do \
	  cmake -S tests/$$c -B $(BUILD_DIR)/$$c -DCMAKE_BUILD_TYPE=Release \
	    -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD_DIR)/stage > /dev/null && \
	  cmake --build $(BUILD_DIR)/$$c -j$(JOBS) > /dev/null && \
	  (cd /tmp && env -u FAULTNAV_DATA_DIR $(CURDIR)/$(BUILD_DIR)/$$c/faultnav_$$c) || exit 1; \
	done
	cmake -S examples/library -B $(BUILD_DIR)/example_library -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD_DIR)/stage > /dev/null
	cmake --build $(BUILD_DIR)/example_library -j$(JOBS) > /dev/null
	cd /tmp && env -u FAULTNAV_DATA_DIR $(CURDIR)/$(BUILD_DIR)/example_library/run_paper_map
	cd /tmp && env -u FAULTNAV_DATA_DIR $(CURDIR)/$(BUILD_DIR)/example_library/plan_in_ompl
	if [ -d $(BUILD_DIR)/stage/lib/python3/dist-packages/faultnav ]; then \
	  cd /tmp && env -u FAULTNAV_DATA_DIR PYTHONPATH=$(CURDIR)/$(BUILD_DIR)/stage/lib/python3/dist-packages \
	    $(PYTHON) $(CURDIR)/tests/consumer_python/check_install.py $(CURDIR)/$(BUILD_DIR)/stage; \
	fi

# The demo installs and builds only what it runs: the CLI and the libraries under it. A later
# `make test` in the same build directory turns the tests back on and keeps what was built.
demo:
	@bash scripts/install-deps.sh demo
	cmake -S . -B $(BUILD_DIR) $(call generator,$(BUILD_DIR)) -DCMAKE_BUILD_TYPE=Release -DFAULTNAV_BUILD_TESTS=OFF -DFAULTNAV_BUILD_BENCHMARKS=OFF \
	  -DFAULTNAV_BUILD_PYTHON=OFF $(CMAKE_FLAGS)
	cmake --build $(BUILD_DIR) -j$(JOBS) --target faultnav_cli
	bash scripts/demo.sh $(BUILD_DIR)/cli/faultnav $(DEMO_OUT)

# Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) $(call generator,$(SANITIZE_DIR)) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFAULTNAV_SANITIZE=ON \
	  -DFAULTNAV_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_DIR) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --test-dir $(SANITIZE_DIR) -L sanitize --output-on-failure --no-tests=error -j$(JOBS)

bench: build
	@for b in $(BUILD_DIR)/bench/bench_*; do [ -x "$$b" ] && "$$b"; done
	@if [ -d $(BUILD_DIR)/python/faultnav ]; then \
	  PYTHONPATH=$(CURDIR)/$(BUILD_DIR)/python $(PYTHON) bench/bench_python_query.py $(BUILD_DIR)/bench/bench_collision; \
	fi

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR) $(DEMO_OUT)
