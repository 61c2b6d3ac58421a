# granular -- build, test, install.
#
#   make                 build the library and every program into build/
#   make check           build and run the whole test suite (TAP, via prove)
#   make check SANITIZE=address,undefined   the same under sanitizers (build-san/)
#   make stress          gransim driven to its edges, asserting it stays sane (tests/stress/, ~2 min)
#   make fuzz            libFuzzer on the stream reader and the scene parser (clang)
#   make demo            run the main pipeline on a small default scene (seconds once built)
#   make bench           speed measurements (not assertions), machine noted
#   make install PREFIX=/usr/local   programs, libgframe, header, pkg-config, man pages,
#                        the Python reader (python/granular) for Debian's python3
#   make clean

CC ?= cc
PREFIX ?= /usr/local
CFLAGS ?= -O2 -g
SANITIZE ?=
# the option tables leave their optional trailing fields (gt_param) zero
WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wno-missing-field-initializers
DEFS := -std=c11 -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64
LIBS := -lgsl -lgslcblas -lz -lm

ifneq ($(SANITIZE),)
O := build-san
CFLAGS += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDFLAGS += -fsanitize=$(SANITIZE)
else
O := build
endif

ALL_CFLAGS = $(DEFS) $(WARN) $(CFLAGS) -Ilib

# The Python reader (python/granular) is tested and installed for Debian's
# python3, the one the package python3-numpy serves (a python3 first on PATH,
# such as pyenv's, often has no numpy); PYTHON=... picks another.  It goes
# where that python3 looks: /usr/lib/python3/dist-packages for PREFIX=/usr,
# PREFIX/lib/pythonX.Y/dist-packages otherwise (on the path for /usr/local).
PYTHON ?= $(if $(wildcard /usr/bin/python3),/usr/bin/python3,python3)
PYTHON_VERSION = $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)
PYTHONDIR ?= $(if $(filter /usr,$(PREFIX)),$(PREFIX)/lib/python3/dist-packages,$(PREFIX)/lib/python$(or $(PYTHON_VERSION),3)/dist-packages)
BIN := $(O)/bin

TOOLS := $(basename $(notdir $(wildcard tools/*.c)))
GF_SRC := $(wildcard lib/gf_*.c)
GT_SRC := $(wildcard lib/gt_*.c)
GS_SRC := $(wildcard lib/gs_*.c)
TEST_SRC := $(wildcard tests/*.c)
BENCH_SRC := $(wildcard bench/*.c)

GF_OBJ := $(GF_SRC:lib/%.c=$(O)/lib/%.o)
GT_OBJ := $(GT_SRC:lib/%.c=$(O)/lib/%.o)
GS_OBJ := $(GS_SRC:lib/%.c=$(O)/lib/%.o)
# the programs' own libraries, in link order: tools, simulator, format
TOOL_LIBS := $(O)/libgtool.a $(O)/libgsim.a $(O)/libgframe.a
PROGS := $(TOOLS:%=$(BIN)/%)
TESTS := $(TEST_SRC:tests/%.c=$(O)/tests/%.t)
BENCHES := $(BENCH_SRC:bench/%.c=$(O)/bench/%)

.SECONDARY:
.PHONY: all check check-long stress demo fuzz bench bad-inputs checkman install uninstall clean deps checkman
all: $(O)/deps.ok $(O)/libgframe.a $(PROGS)

# Headers we need and where they come from: install them when we can.
$(O)/deps.ok:
	@mkdir -p $(O)
	@sh mk/deps.sh "$(CC)"
	@touch $@

$(O)/lib/%.o: lib/%.c $(wildcard lib/*.h) | $(O)/deps.ok
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

# The simulator's inner loops are flat loops over all grains that -O3
# vectorises (element-wise only: the results are the same bits as at -O2).
$(GS_OBJ): CFLAGS += -O3

$(O)/libgframe.a: $(GF_OBJ)
	$(AR) rcs $@ $^

$(O)/libgtool.a: $(GT_OBJ)
	$(AR) rcs $@ $^

$(O)/libgsim.a: $(GS_OBJ)
	$(AR) rcs $@ $^

$(O)/tools/%.o: tools/%.c $(wildcard lib/*.h) $(wildcard tools/*.h) | $(O)/deps.ok
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itools -c -o $@ $<

$(BIN)/%: $(O)/tools/%.o $(TOOL_LIBS)
	@mkdir -p $(BIN)
	$(CC) $(LDFLAGS) -o $@ $^ $(LIBS)

$(O)/tests/%.t: tests/%.c $(wildcard tests/*.h) $(wildcard lib/*.h) $(wildcard tests/fuzz/*) $(TOOL_LIBS) | $(O)/deps.ok
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(TOOL_LIBS) $(LIBS)

$(O)/bench/%: bench/%.c $(wildcard lib/*.h) $(TOOL_LIBS) | $(O)/deps.ok
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TOOL_LIBS) $(LIBS)

# LD_PRELOAD shims that fault a program at an exact moment (tests/shim/),
# built without sanitizers: they only wrap libc calls
SHIMS := $(patsubst tests/shim/%.c,$(O)/tests/shim/%.so,$(wildcard tests/shim/*.c))
$(O)/tests/shim/%.so: tests/shim/%.c
	@mkdir -p $(dir $@)
	$(CC) -shared -fPIC -O2 $(WARN) -o $@ $< -ldl

# Under sanitizers the library's own tests check for leaks too; the programs
# exit on errors and signals without freeing what the OS reclaims anyway, so
# leak detection is off for them (every other sanitizer check stays on).
TOOL_TEST_ENV := $(if $(SANITIZE),ASAN_OPTIONS=detect_leaks=0)
check: all $(TESTS) $(SHIMS)
	@command -v prove >/dev/null || { echo "make: prove (Debian package perl) is needed to run the tests" >&2; exit 1; }
	GRANULAR_BIN=$(abspath $(BIN)) GRANULAR_BUILD=$(abspath $(O)) prove -f $(TESTS)
	$(TOOL_TEST_ENV) GRANULAR_BIN=$(abspath $(BIN)) GRANULAR_BUILD=$(abspath $(O)) PYTHON=$(PYTHON) prove -f tests/*.sh

# Slower checks: cross-checks against MDAnalysis (Debian python3-mdanalysis)
# and a real LAMMPS run (Debian lammps; skipped without lmp),
# and the quick preset of the figure pipeline.
check-long: check
	GRANULAR_BIN=$(abspath $(BIN)) GRANULAR_BUILD=$(abspath $(O)) prove -f tests/long/*.sh
	$(MAKE) -C pipelines PRESET=quick BIN=$(abspath $(BIN)) -j2

# Numerical stability at the edges (tests/stress/README.md): e_n, Gamma, phi,
# dt, mu and friction law, energy balance, far coordinates, a wedged grain.
# Not part of check: about two minutes of simulations.
stress: all
	@command -v prove >/dev/null || { echo "make: prove (Debian package perl) is needed to run the tests" >&2; exit 1; }
	GRANULAR_BIN=$(abspath $(BIN)) GRANULAR_BUILD=$(abspath $(O)) prove -f tests/stress/*.sh

bad-inputs: all
	@bash mk/bad-inputs.sh $(abspath $(BIN))

checkman: all
	@sh mk/checkman.sh $(BIN) $(TOOLS)

demo: all
	@sh mk/demo.sh $(BIN)

# Fuzzing with libFuzzer (clang): the stream reader (every record type and
# encoding; seeds are real streams) and the scene parser; then, with AFL++
# when installed, gframe pack's text parser and gransim's --scene files.  FUZZ_TIME seconds
# each (default 60; the project's campaigns ran 1500).  New crashes are left
# in build-fuzz/; copy them into tests/fuzz/crashes-TARGET/ to keep them as
# regression tests (make check replays both directories).
FUZZ_TIME ?= 60
FUZZ_CC ?= clang
FUZZ_FLAGS := -O1 -g -std=c11 -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 -Ilib -fsanitize=address,undefined
fuzz:
	@command -v $(FUZZ_CC) >/dev/null || { echo "make: fuzzing needs clang (apt-get install clang)" >&2; exit 1; }
	@mkdir -p build-fuzz/obj
	for f in $(GF_SRC); do $(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -c $$f -o build-fuzz/obj/$$(basename $$f .c).o || exit 1; done
	for t in reader scene; do \
	  $(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer tests/fuzz/fuzz_$$t.c build-fuzz/obj/*.o -lz -lm -o build-fuzz/fuzz_$$t || exit 1; \
	  mkdir -p build-fuzz/corpus-$$t && cp tests/fuzz/corpus-$$t/* build-fuzz/corpus-$$t/; \
	  (cd build-fuzz && ./fuzz_$$t -max_total_time=$(FUZZ_TIME) -timeout=10 -rss_limit_mb=2048 corpus-$$t) || exit 1; \
	done
	@# the command-line parsers (gframe pack's text, gransim --scene) with AFL++
	@# (Debian afl++), out of process; crashes land in build-fuzz/afl-*/default/crashes
	@if command -v afl-fuzz >/dev/null && command -v afl-clang-fast >/dev/null; then \
	  $(MAKE) -s O=build-fuzz/afl CC=afl-clang-fast SANITIZE= CFLAGS="-O1 -g" \
	    build-fuzz/afl/bin/gframe build-fuzz/afl/bin/gransim && \
	  AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1 \
	    afl-fuzz -V $(FUZZ_TIME) -m none -t 3000 -i tests/fuzz/corpus-pack -o build-fuzz/afl-pack -- \
	    build-fuzz/afl/bin/gframe pack --dt 1e-5 -o /dev/null @@ && \
	  AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1 \
	    afl-fuzz -V $(FUZZ_TIME) -m none -t 3000 -i tests/fuzz/corpus-scenefile -o build-fuzz/afl-scene -- \
	    build-fuzz/afl/bin/gransim --n 1 --L 4 --transient 0 --time 0 --every 0.01 -q -o /dev/null --scene @@; \
	else echo "make fuzz: afl++ not installed (apt-get install afl++): the command-line parsers were not fuzzed"; fi

bench: all $(BENCHES)
	@sh bench/run.sh $(BIN) $(O)/bench

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include \
	  $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(PREFIX)/share/man/man3 $(DESTDIR)$(PREFIX)/share/man/man5
	install -m 755 $(PROGS) $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(O)/libgframe.a $(DESTDIR)$(PREFIX)/lib
	install -m 644 lib/gframe.h $(DESTDIR)$(PREFIX)/include
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(shell sed -n 's/.*GF_LIB_VERSION "\(.*\)"/\1/p' lib/gframe.h)|' \
	  lib/gframe.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/gframe.pc
	install -m 644 man/man1/*.1 $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 644 man/man3/*.3 $(DESTDIR)$(PREFIX)/share/man/man3
	install -m 644 man/man5/*.5 $(DESTDIR)$(PREFIX)/share/man/man5
	install -d $(DESTDIR)$(PYTHONDIR)/granular
	install -m 644 python/granular/*.py $(DESTDIR)$(PYTHONDIR)/granular

uninstall:
	rm -f $(TOOLS:%=$(DESTDIR)$(PREFIX)/bin/%) $(DESTDIR)$(PREFIX)/lib/libgframe.a \
	  $(DESTDIR)$(PREFIX)/include/gframe.h $(DESTDIR)$(PREFIX)/lib/pkgconfig/gframe.pc
	cd man && for f in */*.[135]; do rm -f $(DESTDIR)$(PREFIX)/share/man/$$f; done
	cd python/granular && for f in *.py; do rm -f $(DESTDIR)$(PYTHONDIR)/granular/$$f; done
	rm -rf $(DESTDIR)$(PYTHONDIR)/granular/__pycache__
	if [ -d $(DESTDIR)$(PYTHONDIR)/granular ]; then rmdir $(DESTDIR)$(PYTHONDIR)/granular; fi

clean:
	rm -rf build build-san
