"""The public namespace: curated, sorted, and shown as ``aiobt.X``."""

from __future__ import annotations

import inspect

import aiobt


class TestPublicNamespace:
    """What ``import aiobt`` offers."""

    def test_all_is_sorted_and_unique(self) -> None:
        """``__all__`` is sorted (dunder names first) and has no duplicates."""
        assert list(aiobt.__all__) == sorted(set(aiobt.__all__))

    def test_all_names_exist(self) -> None:
        """Every name in ``__all__`` is an attribute of the package."""
        missing = [name for name in aiobt.__all__ if not hasattr(aiobt, name)]
        assert missing == []

    def test_no_public_name_is_left_out(self) -> None:
        """Every public class or function the package exposes is listed in ``__all__``."""
        exposed = {
            name
            for name, value in vars(aiobt).items()
            if not name.startswith("_") and (inspect.isclass(value) or inspect.isfunction(value))
        }
        assert exposed <= set(aiobt.__all__)

    def test_objects_report_the_public_module(self) -> None:
        """Classes and functions say they live in ``aiobt``, not in a private module."""
        private = [
            name
            for name in aiobt.__all__
            if (inspect.isclass(obj := getattr(aiobt, name)) or inspect.isfunction(obj))
            and obj.__module__ != "aiobt"
        ]
        assert private == []

    def test_exceptions_form_one_hierarchy(self) -> None:
        """Every exception aiobt exports derives from AiobtError."""
        exceptions = [
            obj
            for name in aiobt.__all__
            if inspect.isclass(obj := getattr(aiobt, name)) and issubclass(obj, BaseException)
        ]
        assert exceptions
        assert all(issubclass(exc, aiobt.AiobtError) for exc in exceptions)

    def test_version_is_a_string(self) -> None:
        """``aiobt.__version__`` is the package version."""
        assert isinstance(aiobt.__version__, str)
        assert aiobt.__version__.count(".") >= 2
