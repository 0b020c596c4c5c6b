"""Pose models: a user's ONNX model (heatmap, SimCC, YOLO-pose, MoveNet, BlazePose) run with
onnxruntime behind one interface, keypoints in the strokelab skeleton order.

    model = load_model("rtmpose-m.onnx")          # card: rtmpose-m.yaml beside it, if any
    people = model(frame_bgr, box=(x0, y0, x1, y1))
    people[0].keypoints  # [18,2] px in the frame, NaN where the model has no such point

Each person is a :class:`vision.person.PersonPose`.
"""

from vision.pose.model import PoseModel, load_model

__all__ = ["PoseModel", "load_model"]
