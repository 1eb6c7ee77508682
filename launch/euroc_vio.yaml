# estimator.vislam on an EuRoC sequence: dataset.euroc plays the rectified stereo pair and
# the IMU in lockstep (as fast as the estimator goes), recorder.flight writes truth.tum and
# estimate.tum for `canopy-eval ate`. Defaults: the reference slice in ../shared/data.
#   build/bin/canopy run launch/euroc_vio.yaml
#   build/bin/canopy run launch/euroc_vio.yaml --set dataset.path=V1_01_easy/mav0 \
#     --set dataset.ground_truth='' --set estimator.calibration.euroc=V1_01_easy/mav0
#   build/bin/canopy-eval ate --ref results/euroc_vio/truth.tum --est results/euroc_vio/estimate.tum --format tum --json
graph: euroc_vio
clock: sim
executor: lockstep
realtime_factor: 0

components:
  dataset:
    type: dataset.euroc
    owns_clock: true
    params: {path: ../shared/data/euroc_v1_01_micro/mav0,
             ground_truth: ../shared/data/euroc_v1_01_micro/gt_V1_01_easy_vicon2gt_openvins.csv}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, tf_static: /tf_static}

  estimator:
    type: estimator.vislam
    params: {calibration.euroc: ../shared/data/euroc_v1_01_micro/mav0}   # its IMU noise; the camera comes from dataset.euroc
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}

  recorder:
    type: recorder.flight
    params: {directory: results/euroc_vio, sample_period_s: 0}
    inputs: {truth: /sim/truth, estimate: /estimator/odometry, update: /estimator/update}
