# What the message catalog and the framework both build on: Time and Duration, and
# MessageTraits (a topic type's name and stamp). Nothing else, so that canopy_msgs
# needs none of the framework's headers.
add_library(canopy_base SHARED src/time.cpp src/message.cpp)
add_library(canopy::base ALIAS canopy_base)
target_include_directories(canopy_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
