# Cross-compiling for an ARM Cortex-M7 with hard floating point (the firmware image,
# firmware/mcu/): arm-none-eabi-gcc with newlib, no operating system.
#   HELI_FIRMWARE_FPU  fpv5-d16 (double precision in hardware, STM32H7/F7-class) or
#                      fpv5-sp-d16 (single precision only: every double is emulated)
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No OS to run a test executable on: try_compile builds static libraries.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(HELI_FIRMWARE_FPU fpv5-d16 CACHE STRING "FPU of the Cortex-M7: fpv5-d16 or fpv5-sp-d16")
set(HELI_CORTEX_M7_FLAGS "-mcpu=cortex-m7 -mfpu=${HELI_FIRMWARE_FPU} -mfloat-abi=hard -mthumb")
set(CMAKE_C_FLAGS_INIT "${HELI_CORTEX_M7_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${HELI_CORTEX_M7_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${HELI_CORTEX_M7_FLAGS}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
