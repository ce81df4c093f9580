"""The shape classifier (seed 001): segments of an RGB-D image -> shape features -> SVM class.

    image = segment_image(rgb, depth, view, projection, exclude=own_pixels)
    model = load_classifier()                      # the shipped model (knowplan train-classifier)
    model.check_classes(scene_classes)             # UnknownClassesError names what it was not trained on
    predictions = model.predict(vectors)           # Prediction(cls | "unknown", confidence, best)

Feature and kernel selection (``select_model``) is the paper's cross-validated search.
Nothing here imports the simulator; training images are rendered by ``sim.classify_training``.
"""

from perception.classify.model import DEFAULT_MODEL, UNKNOWN, Prediction, ShapeClassifier, load_classifier
from perception.params import SegmentParams
from perception.image import ImageSegments, Segment, segment_image
from perception.classify.select import Selection, select_model

__all__ = ["DEFAULT_MODEL", "ImageSegments", "Prediction", "Segment", "SegmentParams", "Selection", "ShapeClassifier",
           "UNKNOWN", "load_classifier", "segment_image", "select_model"]
