# The firmware example, on the desktop and on an emulated Cortex-M4F.
#
#   make GEN=gen                 desktop builds of main.c: build/demo_desktop (double), _f32 (float)
#   make GEN=gen m4              the Cortex-M4F image build/demo_m4.elf (arm-none-eabi-gcc, newlib,
#                                semihosting), with -fstack-usage files and a map beside it
#   make GEN=gen run-m4          ... run under QEMU (-M mps2-an386, -icount): output on stdout;
#                                    send it to a file (> out.txt), not a pipe: QEMU's semihosting
#                                    drops what a full pipe refuses, silently
#
# GEN holds what the desktop wrote: gyros.h, gyros.c, gyros_capacity.h (`rlgdemod export-c --name
# gyros`) and recording.h (make_recording.py). CAPACITY=1 (default) compiles the core with the
# exported capacities (gyros_capacity.h: the least memory); CAPACITY=0 with the core's defaults.
# GUARD=1 (default) runs the demodulator behind the read-error guard, as the package does; GUARD=0
# without it (the package's guard=False), in less memory.
GEN ?= gen
BUILD ?= build
CSRC ?= ../../csrc
CAPACITY ?= 1
GUARD ?= 1
OPT ?= -O2
CC ?= cc
ARM_CC ?= arm-none-eabi-gcc
QEMU ?= qemu-system-arm

HERE := $(abspath .)
GEN_A := $(abspath $(GEN))
BUILD_A := $(abspath $(BUILD))
CSRC_A := $(abspath $(CSRC))
SRCS := $(HERE)/main.c $(wildcard $(CSRC_A)/*.c) $(GEN_A)/gyros.c
DEPS := $(SRCS) $(wildcard $(CSRC_A)/*.h) $(GEN_A)/gyros.h $(GEN_A)/recording.h
CAPFLAG := $(if $(filter 1,$(CAPACITY)),-DRLGD_CONFIG_HEADER='"gyros_capacity.h"',)
COMMON := -std=c99 $(OPT) -fno-math-errno -Wall -Wextra -I$(CSRC_A) -I$(GEN_A) $(CAPFLAG) \
          -DRLGD_EXAMPLE_GUARD=$(GUARD)
ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffunction-sections \
             -fdata-sections -fstack-usage -DRLGD_USE_FLOAT -DRLGD_EXAMPLE_SYSTICK
ARM_LINK := --specs=rdimon.specs -T $(HERE)/mps2_an386.ld -Wl,--gc-sections \
            -Wl,-Map=$(BUILD_A)/demo_m4.map

.PHONY: all desktop m4 run-m4 clean
all: desktop
desktop: $(BUILD_A)/demo_desktop $(BUILD_A)/demo_desktop_f32

$(BUILD_A)/demo_desktop: $(DEPS) | $(BUILD_A)
	$(CC) $(COMMON) $(SRCS) -lm -o $@

$(BUILD_A)/demo_desktop_f32: $(DEPS) | $(BUILD_A)
	$(CC) $(COMMON) -DRLGD_USE_FLOAT $(SRCS) -lm -o $@

m4: $(BUILD_A)/demo_m4.elf
$(BUILD_A)/demo_m4.elf: $(DEPS) $(HERE)/startup_cm4.c $(HERE)/mps2_an386.ld | $(BUILD_A)
	cd $(BUILD_A) && $(ARM_CC) $(COMMON) $(ARM_FLAGS) $(SRCS) $(HERE)/startup_cm4.c \
	    $(ARM_LINK) -lm -o $@

run-m4: $(BUILD_A)/demo_m4.elf
	$(QEMU) -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
	    -icount shift=0 -kernel $<

$(BUILD_A):
	mkdir -p $@

clean:
	rm -rf $(BUILD_A)
