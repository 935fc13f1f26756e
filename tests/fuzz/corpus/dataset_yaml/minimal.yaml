format: skyray-dataset/1
gnss: {obs: gnss/obs.rnx, nav: gnss/nav.rnx}
