# dhrta: the two commands a user needs are `make demo` and `make test`; both do
# `setup` and `build` first when needed.
#
#   make setup   Debian ROS 1 packages, .venv (from /usr/bin/python3,
#                --system-site-packages) with the pinned pip packages; idempotent
#   make build   catkin_make of the repository root into build/ and devel/
#   make test    every test (gtest, rostest, pytest); last line "N passed, N failed"
#   make demo    the default 5-AUV mission, simulated headless to completion
#   make install catkin_make install into INSTALL_DIR (default install/):
#                `source INSTALL_DIR/setup.bash` then works from any folder
#
# BUILD_DIR / DEVEL_DIR / INSTALL_DIR may be overridden to build out of tree.
SHELL := /bin/bash
ROOT := $(CURDIR)
BUILD_DIR ?= $(ROOT)/build
DEVEL_DIR ?= $(ROOT)/devel
INSTALL_DIR ?= $(ROOT)/install
VENV_PY := $(ROOT)/.venv/bin/python3
SETUP_STAMP := $(ROOT)/.venv/.setup-stamp
JOBS ?= 2
# PKGS: optional ';'-separated whitelist of packages to build (default: all).
PKGS ?=

.PHONY: setup build install test demo clean

setup: $(SETUP_STAMP)

$(SETUP_STAMP): tools/setup.sh tools/apt-packages.txt requirements.txt
	bash tools/setup.sh
	touch $@

CATKIN_ARGS = --source $(ROOT) --build $(BUILD_DIR) -DCATKIN_DEVEL_PREFIX=$(DEVEL_DIR) \
	  -DCMAKE_INSTALL_PREFIX=$(INSTALL_DIR) -DPYTHON_EXECUTABLE=$(VENV_PY) -DCMAKE_BUILD_TYPE=Release \
	  -DCATKIN_WHITELIST_PACKAGES="$(PKGS)" -j$(JOBS)

build: setup
	@mkdir -p $(BUILD_DIR)
	@touch $(BUILD_DIR)/CATKIN_IGNORE
	catkin_make $(CATKIN_ARGS)
	@touch $(DEVEL_DIR)/CATKIN_IGNORE
	@# bytecode of the generated messages and the dhrta package, written once here: with
	@# PYTHONDONTWRITEBYTECODE set, each of a mission's ~35 Python processes compiled them
	@# again at import (half of a node's start-up CPU)
	$(VENV_PY) -m compileall -q -j 0 $(DEVEL_DIR)/lib dhrta/src tools > /dev/null

# The installed scripts run $(VENV_PY) (the planners are pip packages in .venv).
install: setup
	@mkdir -p $(BUILD_DIR) $(INSTALL_DIR)
	@touch $(BUILD_DIR)/CATKIN_IGNORE $(INSTALL_DIR)/CATKIN_IGNORE
	catkin_make $(CATKIN_ARGS) install
	@touch $(DEVEL_DIR)/CATKIN_IGNORE
	$(VENV_PY) -m compileall -q -j 0 $(INSTALL_DIR)/lib > /dev/null

test: build
	BUILD_DIR=$(BUILD_DIR) DEVEL_DIR=$(DEVEL_DIR) bash tools/run_tests.sh

demo: build
	source $(DEVEL_DIR)/setup.bash && ROS_IP=127.0.0.1 ROS_HOSTNAME=localhost \
	  rosrun dhrta run_mission --mission $(ROOT)/pddl/missions/default.yaml

clean:
	rm -rf $(BUILD_DIR) $(DEVEL_DIR) $(INSTALL_DIR)
