# canopy_msgs/msg/ScalarStamped: one timestamped number (a signal sample, a metric, a timing).
# Generated from idl/canopy_msgs/msg/ScalarStamped.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: time of the value; frame_id: free (e.g. the signal's name)
float64 value  # the number, in the unit its topic documents
