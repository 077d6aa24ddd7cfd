"""Reads a PowerPoint deck back with python-pptx, as an independent reader,
and prints what the deck tests check as one JSON object: the slide size,
and for each slide its pictures (place, size, pixel size, alt text, and how
many colours the picture has under each text box), its text boxes (place,
text, size in points) and its notes."""
import io
import json
import sys
import zipfile

from PIL import Image
from pptx import Presentation
from pptx.enum.shapes import MSO_SHAPE_TYPE

path = sys.argv[1]
assert zipfile.ZipFile(path).testzip() is None, "a bad CRC"
deck = Presentation(path)
slides = []
for slide in deck.slides:
    pictures, texts = [], []
    for shape in slide.shapes:
        if shape.shape_type == MSO_SHAPE_TYPE.PICTURE:
            pictures.append(shape)
        elif shape.has_text_frame:
            runs = [r for p in shape.text_frame.paragraphs for r in p.runs]
            texts.append({
                "box": [shape.left, shape.top, shape.width, shape.height],
                "text": shape.text_frame.text,
                "points": min(r.font.size.pt for r in runs) if runs else None,
            })
    out = []
    for p in pictures:
        image = Image.open(io.BytesIO(p.image.blob)).convert("RGB")
        sx, sy = image.size[0] / p.width, image.size[1] / p.height
        under = []
        for t in texts:
            x, y, w, h = t["box"]
            crop = image.crop((int((x - p.left) * sx), int((y - p.top) * sy),
                               int((x + w - p.left) * sx), int((y + h - p.top) * sy)))
            under.append(len(crop.getcolors(1 << 24)))
        out.append({
            "box": [p.left, p.top, p.width, p.height],
            "pixels": list(image.size),
            "alt": p._element.nvPicPr.cNvPr.get("descr"),
            "colours_under_text": under,
        })
    notes = slide.notes_slide.notes_text_frame.text if slide.has_notes_slide else None
    slides.append({"pictures": out, "texts": texts, "notes": notes})
print(json.dumps({"size": [deck.slide_width, deck.slide_height], "slides": slides}))
