#!/usr/bin/python3
"""Writes a tiny ONNX stereo "network" for tests: a 1×1 convolution over the 1×2×H×W
input (grey left, grey right) with weights [left_weight, right_weight] and `channels`
output channels — out = left_weight·left + right_weight·right. Not a depth network:
a model with a known answer, to test depth.onnx's pre- and post-processing.

  make_onnx_model.py OUT.onnx WIDTH HEIGHT [LEFT_WEIGHT] [RIGHT_WEIGHT] [CHANNELS]
"""
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    left_weight = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    right_weight = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
    channels = int(sys.argv[6]) if len(sys.argv) > 6 else 1
    weights = np.zeros((channels, 2, 1, 1), dtype=np.float32)
    weights[:, 0, 0, 0] = left_weight
    weights[:, 1, 0, 0] = right_weight
    graph = helper.make_graph(
        [helper.make_node("Conv", ["stereo", "w"], ["disparity"], kernel_shape=[1, 1])],
        "canopy_test_stereo",
        [helper.make_tensor_value_info("stereo", TensorProto.FLOAT, [1, 2, height, width])],
        [helper.make_tensor_value_info("disparity", TensorProto.FLOAT, [1, channels, height, width])],
        [numpy_helper.from_array(weights, "w")])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)])
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, out)


if __name__ == "__main__":
    main()
