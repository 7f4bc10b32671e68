# Builds the embedded loop + SIL plant with one vehicle's generated code:
#   make -C c_runtime GEN=../generated/bluerov2_heavy PRECISION=double [BUILD_DIR=...]
# -> $(BUILD_DIR)/libuvac_loop.so (host shared library, for ctypes) and libuvac_loop.a

GEN       ?= ../generated/bluerov2_heavy
PRECISION ?= double
CC        ?= cc
CFLAGS    ?= -O2
WARNINGS  := -std=c99 -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wfloat-conversion -ffp-contract=off
HERE      := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
GEN_DIR   := $(abspath $(GEN))/$(PRECISION)
BUILD_DIR ?= $(abspath $(GEN))/build/$(PRECISION)/loop

SRC      := $(wildcard $(GEN_DIR)/*.c) $(HERE)/src/uvac_loop.c $(HERE)/src/uvac_sil.c
HEADERS  := $(wildcard $(GEN_DIR)/*.h) $(wildcard $(HERE)/include/*.h)
INCLUDES := -I$(GEN_DIR) -I$(HERE)/include
OBJ      := $(addprefix $(BUILD_DIR)/,$(notdir $(SRC:.c=.o)))

.PHONY: all shared static clean
all: shared static
shared: $(BUILD_DIR)/libuvac_loop.so
static: $(BUILD_DIR)/libuvac_loop.a

$(BUILD_DIR)/libuvac_loop.so: $(SRC) $(HEADERS)
	@mkdir -p $(BUILD_DIR)
	$(CC) $(WARNINGS) $(CFLAGS) -fPIC -shared $(INCLUDES) -o $@ $(SRC) -lm

$(BUILD_DIR)/libuvac_loop.a: $(SRC) $(HEADERS)
	@mkdir -p $(BUILD_DIR)
	$(foreach s,$(SRC),$(CC) $(WARNINGS) $(CFLAGS) $(INCLUDES) -c $(s) -o $(BUILD_DIR)/$(notdir $(s:.c=.o)) &&) true
	$(AR) rcs $@ $(OBJ)

clean:
	rm -rf $(BUILD_DIR)
