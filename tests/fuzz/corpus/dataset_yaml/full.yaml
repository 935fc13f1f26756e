format: skyray-dataset/1
name: tst-drive-2
enu_origin: {lat_deg: 22.3, lon_deg: 114.17, height_m: 10.0}
gnss:
  obs: gnss/obs.rnx
  nav: [gnss/nav.rnx, gnss/nav_bds.rnx]
lidar:
  frames: lidar/frames.csv
attitude: ahrs/attitude.csv
odometry: odom/poses.tum
extrinsics:
  lidar_to_body: {quat_wxyz: [1, 0, 0, 0], translation_m: [0.1, 0, 1.8]}
  antenna_in_body_m: [0, 0, 2.0]
truth: truth/truth.csv
nlos_truth: truth/nlos.csv
