format: skyray-dataset/1
gnss: {ubx: raw.ubx}
extrinsics:
  lidar_to_body: {quat_wxyz: [2, 0, 0, 0], translation_m: [0, 0, 0]}
