# The two commands of the README, and a few more. Every target installs what it needs first.
#   make run            install deps, configure, build, run `pourplan demo` on the built-in scene
#   make test           install deps (with chromium), build, run every test with ctest (what CI runs)
#   make viewer         the web viewer's bundle (npm ci && npm run build in viewer/), part of build
#   make test-sanitize  the unit tests once more under AddressSanitizer + UBSan
#   make bench          build and run bench/, saving JSON to bench/results/
#   make bench-sim      the simulator's pour benchmark (about 40 minutes), bench/results/simulator.json
#   make bench-identify a full 127-pour identification of the cylinder with water (about 11
#                       minutes here), bench/results/identify.json
#   make fuzz           clang + libFuzzer on every loader, FUZZ_SECONDS each (default 600),
#                       two at a time; not part of `make test` (docs/cli.md "Fuzzing")
JOBS ?= $(shell nproc)
BUILD ?= build
BUILD_ASAN ?= build-asan
BUILD_FUZZ ?= build-fuzz
FUZZ_SECONDS ?= 600
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DPOURPLAN_WERROR=ON

.PHONY: all deps deps-browser viewer configure build run test test-sanitize bench bench-sim bench-identify fuzz format clean

all: build

deps:
	@bash scripts/install-deps.sh

deps-browser:
	@bash scripts/install-deps.sh --browser

viewer: deps
	@bash scripts/build-viewer.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure viewer
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	$(BUILD)/apps/pourplan demo

test: deps-browser build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	@cmake -S . -B $(BUILD_ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPOURPLAN_SANITIZE=ON -DPOURPLAN_WERROR=ON \
	  -DPOURPLAN_BUILD_BENCH=OFF > $(BUILD_ASAN).configure.log 2>&1 || (cat $(BUILD_ASAN).configure.log; exit 1)
	@cmake --build $(BUILD_ASAN) -j $(JOBS)
	cd $(BUILD_ASAN) && ctest --output-on-failure -j $(JOBS) -L unit

bench: build
	@mkdir -p bench/results
	$(BUILD)/bench/bench_tables --benchmark_out=bench/results/tables.json --benchmark_out_format=json
	$(BUILD)/bench/bench_robot --benchmark_out=bench/results/robot.json --benchmark_out_format=json
	$(BUILD)/bench/bench_planner --benchmark_out=bench/results/planner.json --benchmark_out_format=json

bench-sim: build
	@mkdir -p bench/results
	$(BUILD)/bench/bench_simulator --benchmark_out=bench/results/simulator.json --benchmark_out_format=json

bench-identify: build
	@mkdir -p bench/results
	$(BUILD)/apps/pourplan identify cylinder --liquid water --runs 127 --jobs 2 --json \
	  --samples $(BUILD)/identify_cylinder_water_samples.json -o $(BUILD)/identify_cylinder_water.yaml \
	  > bench/results/identify.json

fuzz:
	@bash scripts/install-deps.sh --fuzz
	@cmake -S . -B $(BUILD_FUZZ) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DPOURPLAN_FUZZ=ON -DPOURPLAN_SANITIZE=ON -DPOURPLAN_BUILD_TESTS=OFF -DPOURPLAN_BUILD_BENCH=OFF \
	  > $(BUILD_FUZZ).configure.log 2>&1 || (cat $(BUILD_FUZZ).configure.log; exit 1)
	@cmake --build $(BUILD_FUZZ) -j $(JOBS)
	bash scripts/fuzz.sh $(BUILD_FUZZ) $(FUZZ_SECONDS) $(JOBS)

format:
	@find apps bench include src tests -name '*.h' -o -name '*.cc' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_FUZZ) viewer/dist viewer/node_modules $(BUILD).configure.log $(BUILD_ASAN).configure.log \
	  $(BUILD_FUZZ).configure.log
