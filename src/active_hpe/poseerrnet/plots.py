"""PNG figures of a training run: loss curves and predicted-vs-true error maps."""

import matplotlib

matplotlib.use("Agg")   # files only: training runs headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save_loss_curves(train_loss, val_loss, best_epoch, path):
    figure, axis = plt.subplots(figsize=(6, 4))
    epochs = np.arange(1, len(train_loss) + 1)
    axis.semilogy(epochs, train_loss, label="train (augmented)")
    axis.semilogy(epochs, val_loss, label="validation")
    axis.axvline(best_epoch + 1, color="grey", linestyle="--", label=f"best epoch {best_epoch + 1}")
    axis.set_xlabel("epoch")
    axis.set_ylabel("MSE of the error map")
    axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def save_error_maps(predicted, true, grid, path, titles=None):
    """One row per sample: true map, predicted map (camera-relative, azimuth across, elevation up)."""
    count = len(true)
    figure, axes = plt.subplots(count, 2, figsize=(9, 1.7 * count + 0.8), squeeze=False)
    extent = (0.0, 360.0, -0.5, grid.num_elevation - 0.5)    # one row per elevation
    cell_width = 360.0 / grid.num_azimuth
    limit = max(float(np.nanmax(true)), float(np.nanmax(predicted)))
    for row in range(count):
        for column, (name, maps) in enumerate((("true", true), ("predicted", predicted))):
            axis = axes[row, column]
            image = axis.imshow(np.asarray(maps[row]).T, origin="lower", aspect="auto", extent=extent,
                                vmin=0.0, vmax=limit, cmap="viridis")
            best = np.unravel_index(np.nanargmin(maps[row]), grid.shape)
            axis.plot((best[0] + 0.5) * cell_width, best[1], "r*")      # the map's best view
            axis.set_yticks(range(grid.num_elevation), [f"{e:g}" for e in grid.elevations_deg])
            axis.set_title(f"{name}{' - ' + titles[row] if titles else ''}", fontsize=8)
            axis.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("azimuth from the camera (deg, counter-clockwise)", fontsize=8)
    axes[-1, 0].set_ylabel("elevation (deg)", fontsize=8)
    figure.subplots_adjust(hspace=0.6, right=0.86)
    figure.colorbar(image, cax=figure.add_axes([0.89, 0.3, 0.02, 0.4]), label="per-view error")
    figure.savefig(path, dpi=100)
    plt.close(figure)
