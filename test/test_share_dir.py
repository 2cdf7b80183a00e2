"""Package data is found in a source tree and in an installed (non-editable) prefix alike."""

import sys

from pushgrasp_ros.config import CONFIG_DIR, DEFAULT_SCENE, SOURCE_ROOT, share_dir


def test_source_tree_first_then_the_installed_share(tmp_path, monkeypatch):
    src, prefix = tmp_path / "src", tmp_path / "prefix"
    (src / "config").mkdir(parents=True)
    (prefix / "share" / "pkg" / "config").mkdir(parents=True)
    (prefix / "share" / "pkg" / "config" / "pushgrasp.yaml").write_text("")
    monkeypatch.setattr(sys, "prefix", str(prefix))
    # An installed package's "source" is site-packages, which has no config/pushgrasp.yaml.
    assert share_dir("pkg", src, "config/pushgrasp.yaml") == prefix / "share" / "pkg"
    (src / "config" / "pushgrasp.yaml").write_text("")
    assert share_dir("pkg", src, "config/pushgrasp.yaml") == src


def test_this_checkout_uses_its_own_config():
    assert CONFIG_DIR == SOURCE_ROOT / "config" and DEFAULT_SCENE.is_file()
