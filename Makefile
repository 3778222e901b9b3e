# coexplore: `make demo` runs one headless exploration, `make test` runs every test.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
# ROS's Python is Debian's /usr/bin/python3: keep /usr/bin first so nothing picks another python3.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_PYTHON_VERSION := 3
PY := /usr/bin/python3
REPO := $(CURDIR)
# The catkin workspace (override to build elsewhere, e.g. make build WS=/tmp/ws-mine)
WS ?= $(REPO)/build/ws
JOBS ?= 2
SETUP := source $(WS)/devel/setup.bash
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON
export ROS_HOME ?= $(WS)/ros_home

.PHONY: deps build test test-python test-catkin demo clean

deps:
	@if [ "$$(id -u)" -ne 0 ]; then echo "make deps: run as root (apt-get install)"; exit 1; fi
	apt-get update
	DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$(grep -v '^\s*#' deps.txt | xargs)

# The workspace's src/coexplore links every top-level entry of the repository but build/: a link
# to the whole repository would contain the workspace itself, and roslib's resource search
# (rosrun, rostest, roslaunch) follows links without end.
build:
	mkdir -p $(WS)/src
	if [ -L $(WS)/src/coexplore ]; then rm $(WS)/src/coexplore; fi
	mkdir -p $(WS)/src/coexplore
	find $(WS)/src/coexplore -maxdepth 1 -type l -delete
	for entry in $(REPO)/*; do \
	  if [ "$$(basename "$$entry")" != build ]; then ln -sfn "$$entry" $(WS)/src/coexplore/; fi; \
	done
	cd $(WS) && catkin_make $(CATKIN_ARGS) -j$(JOBS) 2>&1 | tail -n 40

test-catkin:
	cd $(WS) && catkin_make run_tests $(CATKIN_ARGS) -j$(JOBS) > $(WS)/run_tests.log 2>&1 || true
	@tail -n 30 $(WS)/run_tests.log
	catkin_test_results --verbose $(WS)/build/test_results

test-python:
	$(SETUP) && cd $(REPO) && $(PY) -m pytest -q test/python

test: deps build
	@status=0; \
	$(MAKE) --no-print-directory test-catkin || status=1; \
	$(MAKE) --no-print-directory test-python || status=$$((status + 2)); \
	case $$status in \
	  0) echo "== make test: ALL TESTS PASSED (catkin gtest/rostest + python) ==";; \
	  1) echo "== make test: FAILED: catkin tests (gtest/rostest/launch checks) ==";; \
	  2) echo "== make test: FAILED: python tests ==";; \
	  *) echo "== make test: FAILED: catkin tests and python tests ==";; \
	esac; \
	exit $$status

clean:
	rm -rf $(REPO)/build
