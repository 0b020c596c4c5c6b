# The published preprocessing and decoding of each pose-model format (vision.pose adapters).
# A model card beside the .onnx overrides any of these, field by field.
#   color: rgb|bgr channel order fed to the model; mean/std: per channel, in 0-255 pixel units
#   (x = (pixel - mean) / std); resize: affine (crop around the person, model aspect kept) or
#   letterbox (whole frame, padded); padding: box enlargement of top-down crops; pad_value: fill
#   outside the image; refine: sub-pixel refinement of heatmap or SimCC peaks (dark, quadratic,
#   none);
#   score_threshold, nms_iou, max_people: detection filtering.
formats:
  heatmap:      # HRNet, ViTPose (MMPose top-down defaults: ImageNet normalisation)
    color: rgb
    mean: [123.675, 116.28, 103.53]
    std: [58.395, 57.12, 57.375]
    resize: affine
    padding: 1.25
    pad_value: 0.0
    refine: dark
    score_threshold: 0.0
    nms_iou: 0.45
    max_people: 1
  simcc:        # RTMPose (MMPose): ImageNet normalisation, affine crop with 1.25 padding
    color: rgb
    mean: [123.675, 116.28, 103.53]
    std: [58.395, 57.12, 57.375]
    resize: affine
    padding: 1.25
    pad_value: 0.0
    refine: dark
    score_threshold: 0.0
    nms_iou: 0.45
    max_people: 1
  yolo_pose:    # Ultralytics YOLOv8/11-pose: RGB / 255, letterbox padded with 114, conf 0.25, NMS 0.45
    color: rgb
    mean: [0.0, 0.0, 0.0]
    std: [255.0, 255.0, 255.0]
    resize: letterbox
    padding: 1.0
    pad_value: 114.0
    refine: none
    score_threshold: 0.25
    nms_iou: 0.45
    max_people: 20
  movenet:      # MoveNet single-pose: int32 pixels 0-255, square input
    color: rgb
    mean: [0.0, 0.0, 0.0]
    std: [1.0, 1.0, 1.0]
    resize: letterbox
    padding: 1.25
    pad_value: 0.0
    refine: none
    score_threshold: 0.0
    nms_iou: 0.45
    max_people: 1
  blazepose:    # MediaPipe BlazePose landmark model: RGB in 0-1, presence threshold 0.5
    color: rgb
    mean: [0.0, 0.0, 0.0]
    std: [255.0, 255.0, 255.0]
    resize: affine
    padding: 1.25
    pad_value: 0.0
    refine: none
    score_threshold: 0.5
    nms_iou: 0.45
    max_people: 1
