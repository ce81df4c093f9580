"""The ontology (Figure 6a) loads through both loaders with the same hierarchy."""

import pytest

from kb import ONTOLOGY_LOADERS, OntologyError, load_ontology
from core.errors import BackendError

REQUIRED = ["TemporalThing", "Event", "VisualObjectPerception", "Grasping", "Releasing", "BaseMotion",
            "TimeInterval", "TimePoint", "SpatialThing", "Robot", "Hand", "Furniture", "Shelf", "Counter",
            "Table", "Basket", "Item", "CoffeeCan", "CookieBox", "SnackCan", "JuiceBottle", "Mug",
            "MathematicalThing", "Pose", "RotationMatrix3D"]


@pytest.mark.parametrize("loader", ["owlready2", "rdflib"])
def test_loader_gives_the_class_hierarchy(loader):
    ontology = load_ontology(loader=loader)
    assert set(REQUIRED) <= set(ontology.classes)
    assert ontology.ancestors("CoffeeCan") >= {"CoffeeCan", "Item", "SpatialThing"}
    assert ontology.is_subclass("VisualObjectPerception", "TemporalThing")
    assert not ontology.is_subclass("Shelf", "Item")
    items = [c for c in ontology.subclasses("Item") if c not in ("Item", "Can", "Box", "Bottle")]
    assert len(items) >= 12


def test_both_loaders_agree():
    a, b = load_ontology(loader="owlready2"), load_ontology(loader="rdflib")
    assert a.closure_pairs() == b.closure_pairs()


def test_properties_are_in_the_rdf_graph():
    ontology = load_ontology(loader="rdflib")
    rows = ontology.graph.query(
        "PREFIX kp: <http://knowplan.org/ontology#> PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#> "
        "SELECT ?p WHERE { ?p rdfs:subPropertyOf kp:spatiallyRelated }")
    names = {str(row[0]).split("#")[1] for row in rows}
    assert names == {"onPhysical", "inFrontOf", "behind", "leftOf", "rightOf", "near", "inside", "occludes"}


def test_hermit_finds_the_ontology_consistent():
    assert load_ontology(loader="owlready2", reasoner=True).consistent is True


def test_unknown_loader_lists_the_known_ones():
    with pytest.raises(BackendError, match="owlready2, rdflib"):
        load_ontology(loader="jena")
    assert ONTOLOGY_LOADERS.names() == ["owlready2", "rdflib"]


def test_missing_file_names_the_path(tmp_path):
    with pytest.raises(OntologyError, match="nope.ttl"):
        load_ontology(tmp_path / "nope.ttl", loader="rdflib")


def test_rdflib_has_no_reasoner():
    with pytest.raises(BackendError, match="HermiT"):
        load_ontology(loader="rdflib", reasoner=True)
