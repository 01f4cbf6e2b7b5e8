# The set-up commands of the README. Each installs the Debian packages first.
.PHONY: demo test install check-readme deps build asan fuzz soak clean format

PRESET ?= release
# `make install` puts the strata binary in $(PREFIX)/bin, the libraries,
# headers and the CMake package (find_package(Strata)) under $(PREFIX).
PREFIX ?= /usr/local

deps:
	bash scripts/install-deps.sh

# A build folder configured by another generator (older checkouts used Unix
# Makefiles) cannot be reconfigured with Ninja: start it afresh.
build: deps
	@if [ -f build/$(PRESET)/CMakeCache.txt ] && \
	  ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' build/$(PRESET)/CMakeCache.txt; then \
	  rm -rf build/$(PRESET); fi
	cmake --preset $(PRESET) > /dev/null
	cmake --build --preset $(PRESET)

demo: build
	./build/$(PRESET)/src/strata/cli/strata run

test: build
	bash scripts/run-tests.sh $(PRESET)

install: build
	cmake --install build/$(PRESET) --prefix $(PREFIX)

# Runs every shell command of the README against the built binary.
check-readme: build
	bash scripts/check-readme.sh build/$(PRESET)/src/strata/cli/strata

asan:
	$(MAKE) test PRESET=asan

# 1000 missions in one process: memory and determinism (tests/soak_test.cc).
soak: build
	ctest --preset $(PRESET) -L soak --output-on-failure

# libFuzzer targets, FUZZ_S seconds each (default 60): scripts/fuzz.sh.
fuzz: deps
	bash scripts/fuzz.sh

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf build
