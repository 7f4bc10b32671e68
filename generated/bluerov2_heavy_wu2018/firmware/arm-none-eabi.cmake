# CMake toolchain file for arm-none-eabi-gcc on the STM32F4 (Cortex-M4F, hard float):
#   cmake -S firmware -B build-firmware     (firmware/CMakeLists.txt takes this file by default)
# No build type: -O2 is what uvac measures (CMake's Release appends -O3).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(UVAC_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "-O2 ${UVAC_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${UVAC_CPU_FLAGS} -Wl,--gc-sections")
