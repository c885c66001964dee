"""One way for the plot scripts to write a result file: into a temporary file beside it that
replaces it whole once written, so a reader (or a run stopped half-way) never sees half a table
or half a picture, and a failed write leaves the old file as it was."""
import contextlib
import os


@contextlib.contextmanager
def published(path):
    """Yields a temporary path beside `path` to write; on success it replaces `path`. The
    temporary name keeps the extension (x.png -> x.png.tmp.png) so matplotlib picks the format
    from it. If the block raises, the temporary file is removed and `path` is untouched."""
    tmp = path + ".tmp" + os.path.splitext(path)[1]
    try:
        yield tmp
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise
    os.replace(tmp, path)


def save_figure(fig, path, dpi=120, bbox_inches="tight", **savefig_args):
    """fig.savefig through published(), at the plots' common resolution and tight bounding box;
    closes the figure either way (a sweep draws dozens)."""
    import matplotlib.pyplot as plt
    try:
        with published(path) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches=bbox_inches, **savefig_args)
    finally:
        plt.close(fig)
