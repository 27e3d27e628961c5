"""scripts/train_poseerrnet: trains PoseErrNet on a hemisphere dataset, exports it to ONNX and writes
loss curves, predicted-vs-true maps, a report and (optionally) the model card."""

import argparse
import collections
import json
import shlex
import sys
import time
from pathlib import Path

import numpy as np

from ..datagen.dataset import load_dataset
from .evaluate_cli import dataset_figures, figures_json, scenario_check
from .export import export_onnx
from .model_card import display_path, write_model_card
from .plots import save_error_maps, save_loss_curves
from .runtime import PoseErrNetRuntime
from .samples import PoseSet, build_samples, split_pose_ids
from .settings import load_settings
from .training import train

ROOT = Path(__file__).resolve().parents[3]
NUM_EXAMPLE_MAPS = 6


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="train_poseerrnet", description=__doc__,
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--dataset", required=True, help="dataset folder (dataset.json + shard_*.npz)")
    parser.add_argument("--config", default=str(ROOT / "config" / "poseerrnet.yaml"), help="model + training settings")
    parser.add_argument("--output", default=str(ROOT / "output" / "poseerrnet" / "poseerrnet.onnx"),
                        help="the exported model")
    parser.add_argument("--run-dir", default=None, help="figures and report (default: beside --output)")
    parser.add_argument("--model-card", default=None, help="also write the model card (markdown) here")
    parser.add_argument("--max-poses", type=int, default=None, help="use only the first N poses (smoke runs)")
    parser.add_argument("--max-epochs", type=int, default=None, help="overrides training.max_epochs")
    parser.add_argument("--num-threads", type=int, default=None, help="overrides training.num_threads (torch)")
    parser.add_argument("--seed", type=int, default=None, help="overrides training.seed")
    parser.add_argument("--eval-dataset", default=None,
                        help="also evaluate on every pose of this dataset (one made with a pose seed training never saw)")
    parser.add_argument("--scenario", default=None,
                        help="also check the field's best views for this scenario's pose (config/scenarios/*.yaml)")
    return parser.parse_args(argv)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    model_config, train_config = load_settings(args.config, max_epochs=args.max_epochs,
                                               num_threads=args.num_threads, seed=args.seed)
    output = Path(args.output)
    run_dir = Path(args.run_dir) if args.run_dir else output.parent / (output.stem + "_run")
    run_dir.mkdir(parents=True, exist_ok=True)
    output.parent.mkdir(parents=True, exist_ok=True)

    dataset = load_dataset(args.dataset)
    pose_set = PoseSet.from_dataset(dataset)
    if args.max_poses is not None:
        pose_set = pose_set.subset(np.sort(pose_set.pose_id)[:args.max_poses])
    grid = pose_set.grid
    splits = split_pose_ids(pose_set.pose_id, train_config.split_fractions, train_config.split_seed)
    samples = {name: build_samples(pose_set.subset(ids)) for name, ids in splits.items()}
    held_out = "test" if len(samples["test"]) else "val"
    print(f"dataset {args.dataset}: {len(pose_set.pose_id)} poses on a {grid.shape} grid; samples "
          + ", ".join(f"{name} {len(s)} ({len(splits[name])} poses)" for name, s in samples.items()), flush=True)

    started = time.time()
    result = train(samples["train"], samples["val"], grid.shape, model_config, train_config,
                   on_epoch=lambda epoch, tl, vl: print(f"epoch {epoch + 1:4d}  train {tl:.6f}  val {vl:.6f}",
                                                        flush=True))
    seconds = time.time() - started
    command = "scripts/train_poseerrnet " + " ".join(shlex.quote(a) for a in argv)
    export_onnx(result.model, grid, output, result.mean_map, metadata={
        "active_hpe.dataset": display_path(args.dataset),
        "active_hpe.split": json.dumps({"fractions": list(train_config.split_fractions),
                                        "seed": train_config.split_seed, "max_poses": args.max_poses}),
        "active_hpe.command": command})

    # The held-out quality is measured on what ships: the ONNX model through the runtime.
    runtime = PoseErrNetRuntime(output)
    held_out_figures = dataset_figures(runtime, dataset, held_out, reference=dataset)
    quality = held_out_figures["quality"]
    evaluations = {}
    if args.eval_dataset:
        unseen = load_dataset(args.eval_dataset)
        evaluations["unseen_dataset"] = {"dataset": display_path(args.eval_dataset), "metadata": unseen.metadata,
                                         **figures_json(dataset_figures(runtime, unseen, "all", reference=dataset))}
    if args.scenario:
        text, checks = scenario_check(runtime, args.scenario)
        evaluations["scenario"] = {"scenario": display_path(args.scenario), "markdown": text, "checks": checks}
    save_loss_curves(result.train_loss, result.val_loss, result.best_epoch, run_dir / "loss_curves.png")
    test = samples[held_out]
    examples = np.random.default_rng(0).choice(len(test), size=min(NUM_EXAMPLE_MAPS, len(test)), replace=False)
    predicted = runtime.predict_features(test.features[examples])
    save_error_maps(predicted, test.targets[examples], grid, run_dir / f"{held_out}_error_maps.png",
                    titles=[f"pose {test.pose_id[i]}, input view az {test.view[i, 0]} el {test.view[i, 1]}"
                            for i in examples])
    report = {"command": command, "dataset": display_path(args.dataset), "dataset_metadata": dataset.metadata,
              "grid": {"num_azimuth": grid.num_azimuth, "elevations_deg": list(grid.elevations_deg)},
              "poses": {name: int(len(ids)) for name, ids in splits.items()},
              "samples": {name: len(s) for name, s in samples.items()}, "held_out_split": held_out,
              "pose_sources": dict(collections.Counter(dataset.pose_source[np.isin(dataset.pose_id, pose_set.pose_id)]
                                                       .tolist())),
              "model": {"encoder_widths": list(model_config.encoder_widths),
                        "decoder_widths": list(model_config.decoder_widths), "dropout": model_config.dropout,
                        "parameters": result.model.num_parameters(), "onnx_bytes": output.stat().st_size},
              "training": {**{k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(train_config).items()},
                           "epochs_run": len(result.train_loss), "best_epoch": result.best_epoch + 1,
                           "best_val_mse": result.val_loss[result.best_epoch], "seconds": round(seconds, 1)},
              "quality": quality.__dict__, "quality_rows": quality.rows(), "run_dir": str(run_dir),
              "held_out": figures_json(held_out_figures), "evaluations": evaluations}
    (run_dir / "report.json").write_text(json.dumps(report, indent=2, default=float) + "\n", encoding="utf-8")
    print(quality.markdown())
    for figures in evaluations.values():
        print(figures["markdown"])
    if args.model_card:
        write_model_card(args.model_card, report, quality.markdown())
        print(f"model card: {args.model_card}")
    print(f"model: {output} ({output.stat().st_size} bytes); figures and report: {run_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
