# canopy_msgs/msg/EstimatorUpdate: the result of one estimator optimisation (per frame):
# Generated from idl/canopy_msgs/msg/EstimatorUpdate.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: latest frame; frame_id: world W
StateEstimate latest  # the newest state
StateEstimate[] changed_states  # states whose estimate changed, incl. latest
CovisibilityEdge[] covisibility  # keyframe covisibility edges (all, or changed)
bool loop_closure  # true when this update closed a loop
float32 tracking_quality  # 0 (lost) .. 1 (good): fraction of expected tracks
uint8 status  # one of the STATUS_ constants

uint8 STATUS_INITIALISING=0  # no estimate yet
uint8 STATUS_TRACKING=1  # tracking: the estimate is good
uint8 STATUS_LOST=2  # tracking lost: propagating with the IMU
