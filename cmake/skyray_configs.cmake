# Named build-time configurations: every capacity of skyray in one table, one
# configuration chosen per build (-DSKYRAY_CONFIG=<name>) and written into ONE
# generated header, <build>/generated/skyray/config.hpp (template:
# cmake/skyray_config.hpp.in). Why each number is what it is: docs/embedded.md,
# "Named configurations". Add a configuration by adding a block below.
#
# The host defaults to hdl32-full (the paper's HDL-32E, N_sw = 200); a
# bare-metal build (CMAKE_SYSTEM_NAME Generic, the Cortex-M7 firmware)
# defaults to vlp16-small, the only one that fits the QEMU mps2-an500 RAM.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(_skyray_default_config vlp16-small)
else()
  set(_skyray_default_config hdl32-full)
endif()
set(SKYRAY_CONFIG ${_skyray_default_config} CACHE STRING "Named capacity configuration: vlp16-small | hdl32-full")
set_property(CACHE SKYRAY_CONFIG PROPERTY STRINGS vlp16-small hdl32-full)

if(SKYRAY_CONFIG STREQUAL "vlp16-small")
  set(SKYRAY_CFG_LIDAR_MODEL VLP-16)        # sensor the frame capacities are sized for
  set(SKYRAY_CFG_LIDAR_LASERS 16)
  set(SKYRAY_CFG_WINDOW_FRAMES 30)          # N_sw: 3 s at 10 Hz
  set(SKYRAY_CFG_POINTS_PER_FRAME 28800)    # every firing of a 10 Hz single-return sweep (16 x 1800)
  set(SKYRAY_CFG_VOXELS_PER_FRAME 12288)    # voxel records a window frame keeps (14 B each: as much memory as 6 B points)
  set(SKYRAY_CFG_VOXEL_SIZE_M 0.5)          # coarse: the paper's 0.5 m march step
  set(SKYRAY_CFG_GRID_SLOTS 65536)          # 2^16 hash slots (x 0.85 load = 55.7 k voxels)
  set(SKYRAY_CFG_BRICK_SLOTS 4096)          # 2^12 occupied 8^3-voxel bricks (x 0.85 = 3.5 k)
  set(SKYRAY_CFG_REVOLUTION_POINTS 28800)   # Velodyne assembler, per buffer (x 2)
elseif(SKYRAY_CONFIG STREQUAL "hdl32-full")
  set(SKYRAY_CFG_LIDAR_MODEL HDL-32E)
  set(SKYRAY_CFG_LIDAR_LASERS 32)
  set(SKYRAY_CFG_WINDOW_FRAMES 200)         # N_sw = 200 (paper)
  set(SKYRAY_CFG_POINTS_PER_FRAME 65536)    # HDL-32E sweep after the range/ego/ground filters
  set(SKYRAY_CFG_VOXELS_PER_FRAME 16384)    # voxel records a window frame keeps (300 s sims: at most 10.2 k)
  set(SKYRAY_CFG_VOXEL_SIZE_M 0.5)
  set(SKYRAY_CFG_GRID_SLOTS 524288)         # 2^19 hash slots (x 0.85 load = 446 k voxels)
  set(SKYRAY_CFG_BRICK_SLOTS 8192)          # 2^13 (x 0.85 = 6.9 k bricks; 300 s sim peaks: medium 2557, deep 3726)
  set(SKYRAY_CFG_REVOLUTION_POINTS 73728)   # HDL-32E sweep: ~69 k returns at 10 Hz
else()
  message(FATAL_ERROR "SKYRAY_CONFIG=${SKYRAY_CONFIG}: unknown configuration (vlp16-small | hdl32-full)")
endif()
# Capacities both configurations share (the GNSS side does not depend on the LiDAR).
set(SKYRAY_CFG_MAX_OBS_PER_EPOCH 64)        # satellites in one epoch (4 constellations in view)
set(SKYRAY_CFG_EPHEMERIS_CAPACITY 160)      # Keplerian records (~2 uploads x GPS+GAL+BDS)
set(SKYRAY_CFG_UBX_RING_BYTES 8192)         # UART ring: ~0.5 s of RAWX + SFRBX at 115 200 Bd
set(SKYRAY_CFG_LIDAR_RING_BYTES 16384)      # Ethernet/pcap ring: 13 Velodyne records (~17 ms)
set(SKYRAY_CFG_XSENS_RING_BYTES 2048)       # UART ring: ~0.4 s of MTData2 at 100 Hz
set(SKYRAY_CFG_ODOMETRY_RING_BYTES 2048)    # pose records from the odometry module (64 B each)
set(SKYRAY_CFG_ATTITUDE_SAMPLES 512)        # 5 s of 100 Hz attitude kept for interpolation
set(SKYRAY_CFG_ODOMETRY_SAMPLES 64)         # 6 s of 10 Hz odometry poses kept

set(SKYRAY_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/cmake/skyray_config.hpp.in ${SKYRAY_GENERATED_DIR}/skyray/config.hpp @ONLY)
message(STATUS "skyray configuration: ${SKYRAY_CONFIG} (${SKYRAY_GENERATED_DIR}/skyray/config.hpp)")
