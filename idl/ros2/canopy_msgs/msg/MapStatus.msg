# canopy_msgs/msg/MapStatus: the mapper's bookkeeping, for people and evaluation.
# Generated from idl/canopy_msgs/msg/MapStatus.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: when measured; frame_id: world W
uint32 submaps  # submaps so far
uint64 memory_bytes  # all submaps together [bytes]
uint64[] submap_bytes  # per submap, in submap order [bytes]
uint64 frames_integrated  # depth frames integrated so far
uint64 frames_dropped  # depth frames dropped: no estimator state with their stamp
