# canopy_msgs/msg/CovisibilityEdge: two keyframes that observe common landmarks.
# Generated from idl/canopy_msgs/msg/CovisibilityEdge.idl by idl/codegen/idl_codegen.py.

uint64 from_id  # keyframe state id
uint64 to_id  # keyframe state id
uint32 shared_landmarks  # number of landmarks both observe (edge weight)
