# Pitatto firmware, host side: the core's tests and the virtual sensor.
#
#   make test        build and run every host test (core, then ports/host)
#   make test-core   only the core's tests (firmware/tests)
#   make sim         build build/pitatto-sim from core/*.c + ports/host/*.c
#   make clean
#
# Everything is built in build/. Dependencies come from the compiler (-MMD),
# so a second `make` does nothing.

ifeq ($(origin CC),default)
CC := gcc
endif
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -O2
DEPFLAGS := -MMD -MP
LDLIBS := -lm

BUILD := build
VECTORS := ../tests/vectors

CORE_SRC := $(wildcard core/*.c)
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o)

# firmware/tests: one binary per test_*.c, each linked with the helpers
TEST_SRC := $(wildcard tests/test_*.c)
TEST_HELPER_SRC := $(filter-out $(TEST_SRC),$(wildcard tests/*.c))
TEST_HELPER_OBJ := $(TEST_HELPER_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/%)

# ports/host: main.c and the modules make the sim; each test_*.c is a test
# linked with the modules (not main.c)
HOST_ALL_SRC := $(wildcard ports/host/*.c)
HOST_TEST_SRC := $(wildcard ports/host/test_*.c)
HOST_SRC := $(filter-out $(HOST_TEST_SRC),$(HOST_ALL_SRC))
HOST_OBJ := $(HOST_SRC:%.c=$(BUILD)/%.o)
HOST_MODULE_OBJ := $(filter-out $(BUILD)/ports/host/main.o,$(HOST_OBJ))
HOST_TEST_BIN := $(HOST_TEST_SRC:ports/host/%.c=$(BUILD)/host_%)
SIM := $(BUILD)/pitatto-sim

# arguments some test binaries need
ARGS_test_vectors := $(VECTORS)
ARGS_host_test_sim := $(SIM)

DEPS := $(CORE_OBJ:.o=.d) $(TEST_HELPER_OBJ:.o=.d) $(TEST_SRC:%.c=$(BUILD)/%.d) \
        $(HOST_OBJ:.o=.d) $(HOST_TEST_SRC:%.c=$(BUILD)/%.d)

.PHONY: all test test-core sim clean
# keep the objects that pattern rules make along the way
.SECONDARY:

all: $(TEST_BIN) $(if $(HOST_SRC),$(SIM) $(HOST_TEST_BIN))

sim: $(SIM)

# Run each test, keep going past a failure, fail at the end if any failed.
define run_tests
	@status=0; for t in $(1); do \
		echo "== $$t"; \
		case "$$t" in \
		$(BUILD)/test_vectors) $$t $(ARGS_test_vectors) || status=1 ;; \
		$(BUILD)/host_test_sim) $$t $(ARGS_host_test_sim) || status=1 ;; \
		*) $$t || status=1 ;; \
		esac; \
	done; exit $$status
endef

test-core: $(TEST_BIN)
	$(call run_tests,$(TEST_BIN))

test: $(TEST_BIN) $(if $(HOST_TEST_SRC),$(SIM) $(HOST_TEST_BIN))
	$(call run_tests,$(TEST_BIN) $(HOST_TEST_BIN))

$(BUILD)/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/test_%: $(BUILD)/tests/test_%.o $(TEST_HELPER_OBJ) $(CORE_OBJ)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

$(BUILD)/host_test_%: $(BUILD)/ports/host/test_%.o $(HOST_MODULE_OBJ) $(CORE_OBJ)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

$(SIM): $(CORE_OBJ) $(HOST_OBJ)
	@test -n "$(HOST_SRC)" || { echo "sim: no sources in ports/host" >&2; exit 1; }
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

clean:
	rm -rf $(BUILD)

-include $(DEPS)
