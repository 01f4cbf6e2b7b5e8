# The two set-up commands of the README. Both install the Debian packages first.
.PHONY: demo test deps build asan fuzz clean format

PRESET ?= release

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

asan:
	$(MAKE) test PRESET=asan

# libFuzzer targets, FUZZ_S seconds each (default 60): scripts/fuzz.sh.
fuzz: deps
	bash scripts/fuzz.sh

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf build
