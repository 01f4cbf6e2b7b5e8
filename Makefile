# The two set-up commands of the README. Both install the Debian packages first.
.PHONY: demo test deps build asan clean format

PRESET ?= release

deps:
	bash scripts/install-deps.sh

build: deps
	cmake --preset $(PRESET) > /dev/null
	cmake --build --preset $(PRESET)

demo: build
	./build/$(PRESET)/src/strata/cli/strata run

test: build
	bash scripts/run-tests.sh $(PRESET)

asan:
	$(MAKE) test PRESET=asan

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf build
