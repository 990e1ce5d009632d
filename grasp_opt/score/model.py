"""The learned models, stored as JSON (never pickles): the grasp score P(y=1 | theta, R) and the image
classifier P(y=1 | theta, I), both logistic regressions on standardised features.

A model file holds, per part: weights, bias, the standardisation (mean, scale), the feature names and the
feature-definition version it was trained with, and a training summary. Loading a model whose version
differs from this code's raises :class:`ModelFileError`: features of another definition cannot be scored.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from grasp_opt.errors import ModelFileError
from grasp_opt.score.features import FEATURE_VERSION, feature_names
from grasp_opt.score.image_features import IMAGE_FEATURE_VERSIONS, image_feature_names

__all__ = ["FORMAT_VERSION", "GraspModel", "LogisticModel", "default_model_path"]

FORMAT_VERSION = 1


@dataclass
class LogisticModel:
    """sigma(w . (x - mean) / scale + b) over named features of one version."""

    weights: np.ndarray
    bias: float
    mean: np.ndarray
    scale: np.ndarray
    feature_names: list[str]
    feature_version: str

    def logit(self, X: np.ndarray) -> np.ndarray:
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != len(self.feature_names):
            raise ModelFileError(
                f"features have {X.shape[-1]} columns but the model was trained on {len(self.feature_names)} "
                f"({self.feature_version})"
            )
        return ((X - self.mean) / self.scale) @ self.weights + self.bias

    def log_prob(self, X: np.ndarray) -> np.ndarray:
        """log P(y=1 | x), numerically stable."""
        return -np.logaddexp(0.0, -self.logit(X))

    def prob(self, X: np.ndarray) -> np.ndarray:
        return np.exp(self.log_prob(X))

    def to_json(self) -> dict:
        return {
            "weights": self.weights.tolist(),
            "bias": float(self.bias),
            "mean": self.mean.tolist(),
            "scale": self.scale.tolist(),
            "feature_names": list(self.feature_names),
            "feature_version": self.feature_version,
        }

    @classmethod
    def from_json(cls, d: dict, where: str) -> LogisticModel:
        try:
            m = cls(
                np.asarray(d["weights"], float),
                float(d["bias"]),
                np.asarray(d["mean"], float),
                np.asarray(d["scale"], float),
                list(d["feature_names"]),
                str(d["feature_version"]),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ModelFileError(f"{where}: malformed logistic model ({exc!r})") from exc
        n = len(m.feature_names)
        if not (m.weights.shape == m.mean.shape == m.scale.shape == (n,)) or np.any(m.scale <= 0):
            raise ModelFileError(f"{where}: weights, mean and scale must each have {n} entries, scale positive")
        return m


@dataclass
class GraspModel:
    """The two learned parts for one robot, and how they were trained."""

    robot: str
    grasp_score: LogisticModel
    image_classifier: LogisticModel | None
    training: dict = field(default_factory=dict)
    #: w in the planner's score log P(y=1 | theta, R) + w log P(y=1 | theta, I), set from validation by
    #: grasp-opt train (grasp_opt.score.evaluation.fit_image_weight; 0 switches the image term off). Files without
    #: the field mean 1 (the paper's product).
    image_weight: float = 1.0

    def save(self, path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        payload = {
            "format_version": FORMAT_VERSION,
            "robot": self.robot,
            "grasp_score": self.grasp_score.to_json(),
            "image_classifier": None if self.image_classifier is None else self.image_classifier.to_json(),
            "training": self.training,
            "image_weight": float(self.image_weight),
        }
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(payload, indent=1) + "\n")
        tmp.replace(path)
        return path

    @classmethod
    def load(cls, path) -> GraspModel:
        path = Path(path)
        if not path.is_file():
            raise ModelFileError(f"{path}: no such model file")
        try:
            raw = json.loads(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError as exc:
            raise ModelFileError(
                f"{path}: not a model file (binary data, not JSON text, at byte {exc.start}); pass a model JSON "
                "written by grasp-opt train, or 'heuristic'"
            ) from exc
        except json.JSONDecodeError as exc:
            raise ModelFileError(f"{path}: not valid JSON ({exc})") from exc
        if not isinstance(raw, dict):
            raise ModelFileError(f"{path}: a model file holds a JSON object; got a {type(raw).__name__}")
        if raw.get("format_version") != FORMAT_VERSION:
            raise ModelFileError(
                f"{path}: format_version {raw.get('format_version')!r}; this code reads {FORMAT_VERSION}"
            )
        score = LogisticModel.from_json(raw.get("grasp_score") or {}, f"{path} grasp_score")
        if score.feature_version != FEATURE_VERSION:
            raise ModelFileError(
                f"{path}: the grasp score was trained on features {score.feature_version!r}, but this code computes "
                f"{FEATURE_VERSION!r}; retrain it (grasp-opt train, see docs/training.md)"
            )
        expected = feature_names(sum(1 for n in score.feature_names if n.startswith("pca3_s1_f")))
        if score.feature_names != expected:
            raise ModelFileError(f"{path}: grasp_score feature_names do not match version {FEATURE_VERSION}")
        image = None
        if raw.get("image_classifier") is not None:
            image = LogisticModel.from_json(raw["image_classifier"], f"{path} image_classifier")
            if image.feature_version not in IMAGE_FEATURE_VERSIONS:
                raise ModelFileError(
                    f"{path}: the image classifier was trained on features {image.feature_version!r}, this code "
                    f"computes {', '.join(IMAGE_FEATURE_VERSIONS)}; retrain it"
                )
            if image.feature_names != image_feature_names(image.feature_version):
                raise ModelFileError(f"{path}: image_classifier feature_names do not match {image.feature_version}")
        weight = raw.get("image_weight", 1.0)
        if isinstance(weight, bool) or not isinstance(weight, int | float) or not (np.isfinite(weight) and weight >= 0):
            raise ModelFileError(f"{path}: image_weight must be a non-negative number; got {weight!r}")
        return cls(str(raw.get("robot", "")), score, image, dict(raw.get("training") or {}), float(weight))

    @property
    def is_heuristic(self) -> bool:
        """True for the heuristic score (:func:`grasp_opt.heuristic_model`), False for a trained model."""
        return self.training.get("kind") == "heuristic"


def default_model_path(robot_name: str) -> Path:
    """Where the shipped default model of a built-in robot lives (inside the package)."""
    return Path(str(resources.files("grasp_opt.models").joinpath(f"{robot_name}.json")))
