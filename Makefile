# envsim: `make test` runs every check; CI (.ci/run) calls exactly this.
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
VPY := $(VENV)/bin/python
CARGO ?= cargo

.PHONY: test rust-check rust-test doc python-test venv wheel bench compare study fmt fuzz cargo-fuzz fmu

test: rust-check rust-test doc python-test

fmt:
	$(CARGO) fmt --all

rust-check:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets --locked -- -D warnings

rust-test:
	$(CARGO) test --workspace --locked

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps --locked

$(VPY):
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet "maturin>=1.9.4,<2" numpy scipy pytest pandas mypy pycrg "dask[distributed]" rainflow fatpack rfcnt fmpy

venv: $(VPY)

# Build the real wheel and install it into the venv.
wheel: $(VPY)
	rm -rf dist
	$(VENV)/bin/maturin build --release --locked --out dist --interpreter $(VPY) --quiet
	$(VPY) -m pip install --quiet --force-reinstall --no-deps dist/*.whl

python-test: wheel
	$(CARGO) build --release --locked --bin envsim
	ENVSIM_BIN=$(CURDIR)/target/release/envsim $(VPY) -m pytest -q tests/python
	cd /tmp && $(CURDIR)/$(VPY) -m mypy.stubtest envsim._envsim

# The FMU (FMI 2.0 co-simulation, linux64) of the tyre on the shipped road
# and .tir (both in resources/; the road and tyre parameters take other files
# by absolute path): $(FMU). docs/fmu.md.
FMU ?= target/fmu/envsim_tyre.fmu
fmu:
	$(CARGO) build --release --locked -p envsim-cli -p envsim-fmu
	mkdir -p $(dir $(FMU))
	target/release/envsim fmu --road examples/data/road.csv --model dec \
	  --tir examples/data/tno_205_60r15.tir --lib target/release/libenvsim_fmu.so -o $(FMU)

# Long mode of the seeded fuzz tests of every reader (make test runs 256
# cases each): FUZZ_CASES cases, release build. FUZZ_CASES=10000000 runs for hours.
FUZZ_CASES ?= 200000
fuzz:
	PROPTEST_CASES=$(FUZZ_CASES) $(CARGO) test --release --locked -p envsim-cli --bin envsim fuzz_
	PROPTEST_CASES=$(FUZZ_CASES) $(CARGO) test --release --locked -p envsim-ringmodel --test fuzz_toml
	PROPTEST_CASES=$(FUZZ_CASES) $(CARGO) test --release --locked -p envsim-ringmodel --test extreme fuzz_
	PROPTEST_CASES=$(FUZZ_CASES) $(CARGO) test --release --locked -p envsim-formats --test fuzz

# libFuzzer targets of the .crg/.rdf/.tir/TOML readers (fuzz/; needs a nightly
# toolchain and `cargo install cargo-fuzz`): FUZZ_TIME seconds each.
FUZZ_TIME ?= 60
cargo-fuzz:
	cd fuzz && for t in crg rdf tir toml; do mkdir -p corpus/$$t && \
	  $(CARGO) +nightly fuzz run -O $$t corpus/$$t seeds/$$t -- -max_total_time=$(FUZZ_TIME) || exit 1; done

bench:
	$(CARGO) bench --bench envelope --bench ring --bench spectral --bench parallel

# one BLAS thread: OpenBLAS's idle server threads otherwise spin on the second core
compare: export OPENBLAS_NUM_THREADS := 1
compare: wheel
	$(CARGO) build --release --locked -p envsim-cli --bin envsim --example io_floor
	$(CARGO) build --release --locked -p envsim-envelope --example timing
	ENVSIM_BIN=$(CURDIR)/target/release/envsim $(VPY) benches/compare_scipy.py
	# fatigue: envsim vs rfcnt and fatpack, and the CLI's memory (benches/fatigue_compare.py)
	ENVSIM_BIN=$(CURDIR)/target/release/envsim $(VPY) benches/fatigue_compare.py
	$(VPY) benches/comfort_scipy.py
	$(CARGO) build --release --locked -p envsim-vehicle --example vehicle_run && $(VPY) benches/vehicle_scipy.py
	# the FMU: fmi2DoStep per 1 ms step from a native host (crates/fmu/benches/host.rs), targets printed
	$(CARGO) bench --locked -p envsim-fmu --bench host

study:
	$(CARGO) run --release --locked --bin envsim -- study --out docs/study
