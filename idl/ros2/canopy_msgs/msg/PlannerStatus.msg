# canopy_msgs/msg/PlannerStatus: one planning attempt of the planner, for people and evaluation.
# Generated from idl/canopy_msgs/msg/PlannerStatus.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: when planned; frame_id: world W
uint64 plan_id  # of the trajectory flown after this attempt
string reason  # why it planned: new goal, trajectory no longer valid, sub-goal reached, periodic, retry
string outcome  # solved, or why not
bool accepted  # the attempt replaced the trajectory (a plan, or hover after a failure)
bool to_subgoal  # the trajectory ends at a known-free sub-goal, not at the goal
bool turned_to_look  # nothing known brought the vehicle closer: it turns towards the goal
float64 planning_ms  # wall time of all attempts [ms]
float64 first_solution_ms  # wall time to the first solution [ms]
float64 path_length_m  # of the path found [m]
uint32 attempts  # goals or sub-goals tried
uint32 submaps_in_subset  # submaps in the subset P planned in
