format: lpvimo-dataset-1
sensors:
  cam0:
    resolution: [8, 4]
    intrinsics: [4, 4, 4, 2]
    distortion_model: none
    polarization_mosaic: true
