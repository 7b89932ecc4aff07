"""PNG pixels for the CLI checks, through Pillow (installed with
python3-matplotlib): png(path) -> (width, height, channels, rows), rows[y]
the bytes of row y (top first), channels interleaved; 8-bit images only."""
from PIL import Image

_CHANNELS = {"L": 1, "LA": 2, "RGB": 3, "RGBA": 4}


def png(path):
    with Image.open(path) as img:
        assert img.format == "PNG", (path, img.format)
        assert img.mode in _CHANNELS, (path, img.mode)  # 8 bits per channel
        w, h = img.size
        ch = _CHANNELS[img.mode]
        data = img.tobytes()
    stride = w * ch
    return w, h, ch, [data[y * stride:(y + 1) * stride] for y in range(h)]
