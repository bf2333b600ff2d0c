"""Registries: normalised lookups, errors that list the choices, one object per name."""

from __future__ import annotations

import pytest

from ovsg.graph.types import NODE_TYPES, RELATION_TYPES
from ovsg.registry import Registry, normalise_name


class Likelihood:
    pass


class Jaccard:
    pass


@pytest.fixture
def scorers() -> Registry[type]:
    registry: Registry[type] = Registry("graph scorer")
    registry.add("likelihood", Likelihood)
    registry.register("ovsg_jaccard")(Jaccard)
    return registry


@pytest.mark.parametrize(
    "name, key",
    [
        ("Likelihood", "likelihood"),
        ("  LIKELIHOOD ", "likelihood"),
        ("ovsg_l", "ovsg-l"),
        ("OVSG-L", "ovsg-l"),
        ("ovsg l", "ovsg-l"),
        ("ovsg __  l", "ovsg-l"),
        ("geometric rule_scorer", "geometric-rule-scorer"),
        ("-rules-", "rules"),
    ],
)
def test_normalise_name(name: str, key: str) -> None:
    assert normalise_name(name) == key


def test_normalise_name_keeps_words_apart() -> None:
    # separators are folded to '-', not removed: "like-lihood" is not "likelihood"
    assert normalise_name("like-lihood") == "like-lihood" != normalise_name("likelihood")
    assert normalise_name("OVSG.L") == "ovsg.l"


@pytest.mark.parametrize("name", ["likelihood", "Likelihood", "LIKELIHOOD", " likelihood "])
def test_lookup_ignores_case_and_padding(scorers: Registry[type], name: str) -> None:
    assert scorers.get(name) is Likelihood
    assert name in scorers


@pytest.mark.parametrize("name", ["ovsg_jaccard", "ovsg-jaccard", "OVSG Jaccard", "ovsg - jaccard"])
def test_lookup_folds_separators(scorers: Registry[type], name: str) -> None:
    assert scorers.get(name) is Jaccard
    assert name in scorers


def test_register_decorator_returns_the_object(scorers: Registry[type]) -> None:
    @scorers.register("Szymkiewicz_Simpson")
    class Overlap:
        pass

    assert Overlap.__name__ == "Overlap"
    assert scorers.get("szymkiewicz-simpson") is Overlap


def test_unknown_name_lists_the_choices(scorers: Registry[type]) -> None:
    with pytest.raises(
        ValueError, match=r"unknown graph scorer 'likelyhood'; choose one of: likelihood, ovsg-jaccard$"
    ):
        scorers.get("likelyhood")
    with pytest.raises(ValueError, match="choose one of"):
        scorers.get("like-lihood")


def test_names_are_sorted_normalised_keys(scorers: Registry[type]) -> None:
    assert scorers.names() == ["likelihood", "ovsg-jaccard"]
    assert list(scorers) == scorers.names()


def test_contains_is_false_for_unknown_and_non_strings(scorers: Registry[type]) -> None:
    assert "jaccard" not in scorers
    assert 3 not in scorers
    assert None not in scorers


def test_duplicate_registration_is_an_error(scorers: Registry[type]) -> None:
    class Other:
        pass

    with pytest.raises(ValueError, match="graph scorer named 'likelihood' is already registered"):
        scorers.add("Likelihood", Other)
    with pytest.raises(ValueError, match="'ovsg-jaccard' is already registered"):
        scorers.register("OVSG Jaccard")(Other)
    assert scorers.get("likelihood") is Likelihood  # the first one stays
    assert scorers.get("ovsg-jaccard") is Jaccard


def test_registering_the_same_object_again_is_harmless(scorers: Registry[type]) -> None:
    scorers.add("LIKELIHOOD", Likelihood)  # e.g. a module imported twice
    assert scorers.names() == ["likelihood", "ovsg-jaccard"]


@pytest.mark.parametrize("name", ["", "   ", "_", "-_ -"])
def test_empty_name_cannot_be_registered(scorers: Registry[type], name: str) -> None:
    with pytest.raises(ValueError, match="empty name"):
        scorers.add(name, Likelihood)


def test_built_in_type_registries() -> None:
    assert {"agent", "object", "region"} <= set(NODE_TYPES.names())
    assert NODE_TYPES.get("Region").encoder == "name"
    assert RELATION_TYPES.get("Spatial").encoder == "pose"
    assert RELATION_TYPES.get("ABSTRACT").encoder == "words"
    with pytest.raises(ValueError, match="unknown relation type 'magic'; choose one of: .*abstract"):
        RELATION_TYPES.get("magic")


def test_lazy_entry_is_listed_and_imports_its_module_on_lookup(tmp_path, monkeypatch) -> None:
    registry: Registry[type] = Registry("widget")
    (tmp_path / "lazy_widget_module.py").write_text(
        "from tests_registry_target import REGISTRY\n@REGISTRY.register('late one')\nclass Late: ...\n"
    )
    (tmp_path / "tests_registry_target.py").write_text("REGISTRY = None\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import tests_registry_target

    monkeypatch.setattr(tests_registry_target, "REGISTRY", registry)
    registry.add_lazy("late one", "lazy_widget_module")
    assert "late-one" in registry and registry.names() == ["late-one"]
    import sys

    assert "lazy_widget_module" not in sys.modules
    assert registry.get("Late_One").__name__ == "Late"
    assert "lazy_widget_module" in sys.modules


def test_lazy_module_that_does_not_register_is_an_error(tmp_path, monkeypatch) -> None:
    registry: Registry[type] = Registry("widget")
    (tmp_path / "registers_nothing.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path))
    registry.add_lazy("ghost", "registers_nothing")
    with pytest.raises(RuntimeError, match="did not register the widget 'ghost'"):
        registry.get("ghost")


def test_lazy_name_cannot_shadow_an_entry(scorers: Registry[type]) -> None:
    name = scorers.names()[0]
    with pytest.raises(ValueError, match="already registered"):
        scorers.add_lazy(name, "some.module")


def test_built_in_lazy_entries_are_listed_without_importing() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from ovsg.scorers import SCORERS; from ovsg.spatial.scorer import SPATIAL_SCORERS\n"
        "print('gnn' in SCORERS, 'srp' in SPATIAL_SCORERS, 'ovsg.scorers.gnn_scorer' in sys.modules, "
        "'ovsg.spatial.srp_scorer' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["True", "True", "False", "False"]
