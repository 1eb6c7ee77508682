# depth.truth comes next
