"""Point-cloud perception (seeds 003 and 001): depth images -> clouds -> objects -> features -> relations.

Public API::

    points = clouds_from_views(views, bounds=workspace)   # DepthView: depth + view/projection
    cloud = preprocess(points, params)                    # outliers, voxels, normals, RANSAC plane
    objects = segment(cloud, params)                      # Entity per DBSCAN cluster
    features = recognise_features(objects, recognisers, params)
    relations = recognise_relations(features, recognisers, params)
    image = segment_image(rgb, depth, view, projection)   # the same planes and DBSCAN on one
                                                          # RGB-D image, each object with its pixels

It never imports the simulator: any camera that hands out a ``DepthView`` will do.
"""

from perception.cloud import Cloud, DepthView, cloud_from_view, clouds_from_views, preprocess
from perception.entity import BBox, Entity
from perception.image import ImageSegments, Segment, segment_image
from perception.params import PerceptionParams, SegmentParams
from perception.pipeline import recognise_features, recognise_relations
from perception.registry import CONVERSES, FEATURES, RELATIONS, VERTICAL, Recognisers
from perception.segment import clusters, object_entity, segment

__all__ = ["CONVERSES", "VERTICAL", "BBox", "Cloud", "DepthView", "Entity", "FEATURES", "PerceptionParams", "RELATIONS", "Recognisers",
           "ImageSegments", "Segment", "SegmentParams",
           "cloud_from_view", "clouds_from_views", "clusters", "object_entity", "preprocess",
           "recognise_features", "recognise_relations", "segment", "segment_image"]
