# canopy_msgs/msg/SimStatus: the simulator's view of the run (evaluation only).
# Generated from idl/canopy_msgs/msg/SimStatus.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: sim time; frame_id: world W
uint32 collisions  # contacts so far (a contact counts once until it ends)
bool in_contact  # the drone's sphere touches something now
geometry_msgs/Point last_contact  # where the last contact began, in W [m]
string last_contact_with  # "ground" or "tree <index>" (index into trees.csv)
