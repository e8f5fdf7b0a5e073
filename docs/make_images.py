"""Render the pictures in README.md and docs/ with solidgen itself: `python docs/make_images.py`."""

from pathlib import Path

from solidgen import showcase
from solidgen.cli.models import run_script

HERE = Path(__file__).parent
IMAGES = HERE / "images"
EXAMPLES = HERE.parent / "examples"


def main() -> None:
    IMAGES.mkdir(exist_ok=True)
    for name, build in showcase.SHOWCASE.items():
        build().save(IMAGES / f"{name}.png", width=480, height=360)
    for script in sorted(EXAMPLES.glob("*.py")):
        run_script(script, {}).save(IMAGES / f"example_{script.stem}.png", width=480, height=360)


if __name__ == "__main__":
    main()
