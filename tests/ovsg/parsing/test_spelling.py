"""Misspellings are read as the scene's words only when one scene word is near enough."""

from __future__ import annotations

from ovsg.parsing.spelling import edit_distance, scene_spelling, split_compound


def test_edit_distance_counts_a_swap_as_one_edit_and_caps_at_the_limit() -> None:
    assert edit_distance("chiar", "chair", 2) == 1
    assert edit_distance("shelf", "shelf", 2) == 0
    assert edit_distance("lamp", "wardrobe", 2) == 3  # capped: limit + 1


def test_a_misspelling_near_one_scene_word_is_that_word() -> None:
    assert scene_spelling("bookshlef", ["bookshelf", "book", "shelf"]) == "bookshelf"
    assert scene_spelling("dsk", ["desk", "disk"]) is None  # two words one edit away: no guess
    assert scene_spelling("dsk", ["desk", "lamp"]) == "desk"
    assert scene_spelling("ab", ["a"]) is None  # too short to correct
    assert scene_spelling("tabel", ["chair"]) is None


def test_a_run_together_name_splits_into_the_scene_name() -> None:
    assert split_compound("trashcan", ["trash can", "can"]) == ["trash", "can"]
    assert split_compound("trashcan", ["can"]) is None
