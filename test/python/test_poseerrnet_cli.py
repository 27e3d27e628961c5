import json

import numpy as np
import pytest

from active_hpe.hemisphere import HemisphereGrid
from active_hpe.poseerrnet import PoseErrNetRuntime
from active_hpe.poseerrnet import evaluate_cli, train_cli
from active_hpe.poseerrnet.model_card import NOT_YET_RUN, augmentation_summary, replace_robustness_section
from active_hpe.poseerrnet.synthetic import write_dataset

GRID = HemisphereGrid(num_azimuth=8, elevations_deg=(0.0, 30.0))


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    folder = tmp_path_factory.mktemp("poseerrnet_cli")
    write_dataset(folder / "dataset", GRID, num_poses=20, seed=5, poses_per_shard=6)
    write_dataset(folder / "unseen", GRID, num_poses=6, seed=6, renders=3)
    argv = ["--dataset", str(folder / "dataset"), "--output", str(folder / "model.onnx"),
            "--model-card", str(folder / "card.md"), "--max-epochs", "3", "--eval-dataset", str(folder / "unseen")]
    assert train_cli.main(argv) == 0
    return folder


def test_training_command_writes_model_figures_report_and_card(trained):
    for name in ("model.onnx", "card.md", "model_run/loss_curves.png", "model_run/test_error_maps.png",
                 "model_run/report.json"):
        assert (trained / name).stat().st_size > 0, name
    report = json.loads((trained / "model_run" / "report.json").read_text())
    assert report["poses"] == {"train": 16, "val": 2, "test": 2}
    # Two renders of every view, each an input unless the synthetic HPE missed the person there.
    assert 0.5 * 16 * 8 * 2 * 2 < report["samples"]["train"] <= 16 * 8 * 2 * 2
    assert report["training"]["epochs_run"] == 3
    unseen = report["evaluations"]["unseen_dataset"]
    assert unseen["noise_floor"]["renders"] == 3 and unseen["quality"]["num_poses"] == 6
    card = (trained / "card.md").read_text()
    assert "| Pearson r, all cells |" in card and "--max-epochs 3" in card and NOT_YET_RUN in card
    assert "| 10 nearest of 16 training poses by the true 3-D skeleton |" in card
    assert "a pose seed training never used" in card and "| share that does not repeat (noise) |" in card
    assert f"augmentation: {augmentation_summary(report['training'])};" in card
    runtime = PoseErrNetRuntime(trained / "model.onnx")
    assert runtime.grid == GRID and json.loads(runtime.metadata["active_hpe.split"])["seed"] == 0


def test_evaluation_command_reproduces_the_held_out_table(trained, capsys):
    capsys.readouterr()
    assert evaluate_cli.main(["--model", str(trained / "model.onnx")]) == 0
    table = capsys.readouterr().out
    report = json.loads((trained / "model_run" / "report.json").read_text())
    assert f"| held-out samples (pose x render x input view) | {report['samples']['test']} |" in table
    assert f"| MSE of the map | {report['quality']['mse']:.5f} |" in table
    # The training dataset is in the model's metadata: the predictors that know the true pose are compared.
    for name, quality in report["held_out"]["pose_baselines"].items():
        assert f"| {name} | {quality['mse']:.5f} | {quality['predicted_best_error']:.4f} |" in table
    assert len(report["held_out"]["pose_baselines"]) == 2


def test_the_card_names_every_training_noise_that_is_on():
    training = {"keypoint_noise": 0.013, "keypoint_noise_low_confidence": 0.03, "keypoint_noise_tail": 0.9,
                "confidence_noise": 0.05, "confidence_logit_noise": 0.37, "mirror": False}
    assert augmentation_summary(training) == ("keypoint jitter 0.013 spine lengths + 0.03 x (1 - confidence), log-normal "
                                       "spread 0.9; confidence jitter 0.05 (relative) and 0.37 on its logit")


def test_robustness_section_is_replaced_in_place(trained):
    card = trained / "card.md"
    replace_robustness_section(card, "| T1 | 1 |")
    text = card.read_text()
    assert "| T1 | 1 |" in text and NOT_YET_RUN not in text and text.count("robustness:begin") == 1
    (trained / "plain.md").write_text("no markers")
    with pytest.raises(ValueError):
        replace_robustness_section(trained / "plain.md", "x")


def test_unknown_config_keys_are_refused(tmp_path):
    from active_hpe.poseerrnet.settings import load_settings
    (tmp_path / "bad.yaml").write_text("training:\n  learning_rat: 0.1\n")
    with pytest.raises(ValueError, match="learning_rat"):
        load_settings(tmp_path / "bad.yaml")
    (tmp_path / "ok.yaml").write_text("model:\n  encoder_widths: [8, 8, 8, 4]\ntraining:\n  patience: 3\n")
    model, training = load_settings(tmp_path / "ok.yaml", max_epochs=7, seed=None)
    assert model.encoder_widths == (8, 8, 8, 4) and training.patience == 3 and training.max_epochs == 7
    assert np.isclose(sum(training.split_fractions), 1.0)


def test_the_repository_config_is_valid():
    from active_hpe.poseerrnet.settings import load_settings
    model, training = load_settings(train_cli.ROOT / "config" / "poseerrnet.yaml")
    assert len(model.encoder_widths) == 4 and training.num_threads == 1


def test_best_view_check_turns_the_field_back_to_absolute_azimuth(trained):
    from active_hpe.poseerrnet.pose_check import check_best_views
    from active_hpe.poseerrnet.synthetic import _record, generate
    runtime = PoseErrNetRuntime(trained / "model.onnx")
    record = _record(generate(GRID, 1, seed=8, renders=3), 0)
    checks = check_best_views(record, runtime)
    assert [c.input_name for c in checks] == ["front"] * 2 + ["side"] * 2 + ["behind"] * 2
    directions = GRID.directions()
    truth = np.mean(np.concatenate([record.errors[None], record.rerenders.errors]), axis=0)
    for check in checks:
        column, row = check.input_view
        relative, _ = runtime.predict(record.keypoints[column, row], record.confidence[column, row],
                                      GRID.elevations[row])
        if relative is None:   # the synthetic HPE missed the person there: no field
            assert check.field_best is None and np.isnan(check.angle_deg)
            continue
        best = np.unravel_index(np.argmin(np.roll(relative, column, axis=0)), GRID.shape)
        assert check.field_best == best and check.truth_best == np.unravel_index(np.argmin(truth), truth.shape)
        angle = np.degrees(np.arccos(np.clip(directions[best] @ directions[check.truth_best], -1, 1)))
        assert check.angle_deg == pytest.approx(angle, abs=1e-6)
