# coexplore: `make demo` runs one headless exploration, `make test` runs every test.
SHELL := /bin/bash
.SHELLFLAGS := -e -o pipefail -c
# ROS's Python is Debian's /usr/bin/python3: keep /usr/bin first so nothing picks another python3.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_PYTHON_VERSION := 3
PY := /usr/bin/python3
REPO := $(CURDIR)
# The catkin workspace (override to build elsewhere, e.g. make build WS=/tmp/ws-mine)
WS ?= $(REPO)/build/ws
JOBS ?= 2
SETUP := source $(WS)/devel/setup.bash
# make install: the install space (bin/coexplore, lib/, share/coexplore/, setup.bash) goes here
PREFIX ?= $(REPO)/build/install
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON \
  -DCMAKE_INSTALL_PREFIX=$(PREFIX)
export ROS_HOME ?= $(WS)/ros_home

# Python tests that exercise the C++ core through the bindings (run under the sanitizers too)
SAN_PYTESTS ?= test/python/test_frontiers.py test/python/test_property_frontiers.py test/python/test_sim_mapping_log_odds.py

.PHONY: deps build install lint rosdep-check test test-python test-catkin test-install demo clean sanitize screenshot test-slow

deps:
	@if [ "$$(id -u)" -ne 0 ]; then echo "make deps: run as root (apt-get install)"; exit 1; fi
	apt-get -o DPkg::Lock::Timeout=600 update
	DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends $$(grep -v '^\s*#' deps.txt | xargs)

# The workspace's src/coexplore links every top-level entry of the repository but build/: a link
# to the whole repository would contain the workspace itself, and roslib's resource search
# (rosrun, rostest, roslaunch) follows links without end.
define link_workspace
	mkdir -p $(1)/src
	if [ -L $(1)/src/coexplore ]; then rm $(1)/src/coexplore; fi
	mkdir -p $(1)/src/coexplore
	find $(1)/src/coexplore -maxdepth 1 -type l -delete
	for entry in $(REPO)/*; do \
	  if [ "$$(basename "$$entry")" != build ]; then ln -sfn "$$entry" $(1)/src/coexplore/; fi; \
	done
endef

build:
	$(call link_workspace,$(WS))
	cd $(WS) && catkin_make $(CATKIN_ARGS) -j$(JOBS) 2>&1 | tail -n 40

# A released-package install: `make install PREFIX=/opt/coexplore`, then
# `source /opt/coexplore/setup.bash` (DESTDIR=... stages it elsewhere, as packagers do).
install: build
	cd $(WS) && catkin_make install $(CATKIN_ARGS) -j$(JOBS) 2>&1 | tail -n 3
	@echo "== make install: $(DESTDIR)$(PREFIX) (source $(PREFIX)/setup.bash)"

# package.xml against rosdep (tools/rosdep_check.sh: online sources, else Debian's + rosdistro's
# rules kept in tools/rosdep/) and catkin_lint (its false positives: comments in CMakeLists.txt).
ROSDEP_HOME := $(WS)/rosdep_home
rosdep-check:
	bash $(REPO)/tools/rosdep_check.sh $(ROSDEP_HOME)
lint: rosdep-check
	cd $(REPO) && ROS_HOME=$(ROSDEP_HOME) catkin_lint -W1 --strict --rosdistro noetic .

# Installs (DESTDIR staging) and runs everything from the install space with the checkout and
# the workspace hidden (test/install/test_install_space.py).
test-install:
	cd $(REPO) && COEXPLORE_WS=$(WS) $(PY) -m pytest -q -p no:cacheprovider test/install

# AddressSanitizer + UndefinedBehaviorSanitizer build of the C++ core, its gtests and the Python
# bindings in a workspace of its own; runs the gtests and the binding tests under the sanitizers.
SAN_WS ?= $(REPO)/build/sanitize
SAN_RUNTIME = $$(gcc -print-file-name=libasan.so):$$(gcc -print-file-name=libubsan.so)
sanitize:
	$(call link_workspace,$(SAN_WS))
	cd $(SAN_WS) && catkin_make -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOEXPLORE_SANITIZE=ON \
	  -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON -j$(JOBS) 2>&1 | tail -n 5
	cd $(SAN_WS) && catkin_make tests -DCOEXPLORE_SANITIZE=ON -j$(JOBS) 2>&1 | tail -n 3
	export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1; \
	for t in $(SAN_WS)/devel/lib/coexplore/test_*; do echo "== $$t"; $$t --gtest_brief=1; done
	source $(SAN_WS)/devel/setup.bash && cd $(REPO) && \
	  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 LD_PRELOAD=$(SAN_RUNTIME) \
	  $(PY) -m pytest -q -p no:cacheprovider $(SAN_PYTESTS)
	@echo "== make sanitize: C++ core gtests and Python binding tests clean under ASan + UBSan =="

test-catkin:
	cd $(WS) && catkin_make run_tests $(CATKIN_ARGS) -j$(JOBS) > $(WS)/run_tests.log 2>&1 || true
	@tail -n 30 $(WS)/run_tests.log
	catkin_test_results --verbose $(WS)/build/test_results

test-python:
	$(SETUP) && cd $(REPO) && $(PY) -m pytest -q test/python

# Slow checks kept out of `make test`: every shipped world explored by every strategy (issue 4).
SLOW_ARGS ?=
test-slow: build
	$(SETUP) && cd $(REPO) && $(PY) test/slow/sim_exploration.py --workers $(JOBS) $(SLOW_ARGS)

test: deps build
	@status=0; failed=""; \
	$(MAKE) --no-print-directory lint || { status=1; failed="$$failed lint(rosdep/catkin_lint)"; }; \
	$(MAKE) --no-print-directory test-catkin || { status=1; failed="$$failed catkin(gtest/rostest/launch checks)"; }; \
	$(MAKE) --no-print-directory test-python || { status=1; failed="$$failed python"; }; \
	$(MAKE) --no-print-directory test-install || { status=1; failed="$$failed install-space"; }; \
	if [ $$status -eq 0 ]; then \
	  echo "== make test: ALL TESTS PASSED (lint, catkin gtest/rostest, python, install space) =="; \
	else echo "== make test: FAILED:$$failed =="; fi; \
	exit $$status

# One headless exploration over ROS: sim.launch (office, 3 robots, coexplore, lockstep, as fast
# as possible) on a master of its own; the recorder ends the launch, prints the summary and
# writes summary.json, series.csv, goals.csv and map.png (final map + trajectories) to DEMO_DIR.
DEMO_DIR ?= $(REPO)/build/demo
DEMO_ARGS ?= world:=office robots:=3 strategy:=coexplore seed:=0
demo: deps build
	rm -rf $(DEMO_DIR) && mkdir -p $(DEMO_DIR)
	@echo "== make demo: roslaunch coexplore sim.launch headless:=true $(DEMO_ARGS) (log: $(DEMO_DIR)/launch.log)"
	@$(SETUP) && port=$$($(PY) -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])') && \
	  export ROS_MASTER_URI=http://localhost:$$port && \
	  timeout 300 roslaunch -p $$port coexplore sim.launch headless:=true $(DEMO_ARGS) \
	    results_dir:=$(DEMO_DIR) > $(DEMO_DIR)/launch.log 2>&1 || \
	  { echo "== make demo: FAILED, see $(DEMO_DIR)/launch.log"; tail -n 30 $(DEMO_DIR)/launch.log; exit 1; }
	@$(SETUP) && $(PY) -m coexplore.evaluation.summary_check $(DEMO_DIR) || { echo "== make demo: FAILED: no valid summary, see $(DEMO_DIR)/launch.log"; exit 1; }
	@grep '^{"world"' $(DEMO_DIR)/launch.log
	@$(PY) -c 'import json, sys; s = json.load(open(sys.argv[1])); \
	  print("== make demo: {world}, {strategy}, {n_robots} robots: {state} at {sim_time:.0f} s sim time, coverage {final_coverage:.3f}, {distance_total:.0f} m driven, {wall_time:.1f} s wall ({rtf:.0f}x real time)".format( \
	    state="explored" if s["completed"] else "NOT complete", rtf=s["sim_time"] / max(s["wall_time"], 1e-9), **s))' $(DEMO_DIR)/summary.json
	@echo "== make demo: picture of the explored map: $(DEMO_DIR)/map.png (results: $(DEMO_DIR)/summary.json, series.csv, goals.csv)"

# rviz under Xvfb during a short exploration -> docs/rviz.png
screenshot: build
	$(SETUP) && $(REPO)/rviz/screenshot.sh $(REPO)/docs/rviz.png office 3 35

clean:
	rm -rf $(REPO)/build
