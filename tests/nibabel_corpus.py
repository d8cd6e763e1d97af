#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The public corpus: every file of python3-nibabel's test data that nibabel reads as a 3-D or
4-D image, read by `seedlings-cli info --json` and compared with nibabel (dims, spacing, the RAS
affine, the value range and two checksums of the values after scaling, for the first and last
frame and the time MIP of 4-D files). Formats we do not read must exit 2 naming the format. The
.hdr headers nibabel ships without their .img get a made-up .img (so their real headers are
read), and nibabel writes a few files we compare too (NIfTI-1/NIfTI-2 pairs, ANALYZE).
Also nibabel's DICOM files, against pydicom. Exit 0 green, 1 a mismatch, 77 nibabel missing.

usage: nibabel_corpus.py SEEDLINGS_CLI [WORK_DIR]
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import warnings

try:
    import numpy as np
    import nibabel as nib
except ImportError:
    print("SKIP: python3-nibabel not installed (scripts/install-deps.sh --test)")
    sys.exit(77)

warnings.simplefilter("ignore")
NIB = os.path.dirname(nib.__file__)
DATA = os.path.join(NIB, "tests", "data")
NICOM = os.path.join(NIB, "nicom", "tests", "data")
# Formats nibabel reads that we refuse: the word the refusal must contain.
REFUSED = {".head": "AFNI", ".brik": "AFNI", ".brik.gz": "AFNI", ".par": "PAR/REC", ".rec": "PAR/REC",
           ".mgz": "MGH", ".mgh": "MGH"}
failures = []
checked = []


def fail(what):
    failures.append(what)
    print("FAIL", what)


def cli(args):
    p = subprocess.run([CLI] + args, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def info(path, frame=None):
    args = ["info", path, "--json"] + (["--frame", str(frame)] if frame is not None else [])
    code, out, err = cli(args)
    if code != 0:
        return None, err.strip()
    return json.loads(out), err


def checksums(a):
    """Sum and position-weighted sum, x fastest, over finite values (seedlings-cli info)."""
    flat = np.asarray(a, dtype=np.float64).ravel(order="F")
    w = (np.arange(flat.size) % 251) + 1.0
    ok = np.isfinite(flat)
    return flat[ok].sum(), (flat[ok] * w[ok]).sum(), np.abs(flat[ok]).sum(), (np.abs(flat[ok]) * w[ok]).sum()


def close(a, b, tol):
    return abs(a - b) <= tol


def reorder_to(ours_affine, nib_affine, arr3):
    """nibabel's grid in our axis order: a permutation and flips matching our affine's columns."""
    A = np.asarray(ours_affine)
    N = np.asarray(nib_affine, dtype=np.float64)
    perm, flips = [], []
    for a in range(3):
        dots = [abs(np.dot(A[:3, a], N[:3, p])) / (np.linalg.norm(N[:3, p]) * np.linalg.norm(A[:3, a]) + 1e-30)
                for p in range(3)]
        p = int(np.argmax(dots))
        perm.append(p)
        flips.append(np.dot(A[:3, a], N[:3, p]) < 0)
    if sorted(perm) != [0, 1, 2]:
        return None, None, None
    axes = perm + list(range(3, arr3.ndim))
    out = np.transpose(arr3, axes)
    M = np.eye(4)
    M[:3, 3] = N[:3, 3]
    for a in range(3):
        col = N[:3, perm[a]]
        n = arr3.shape[perm[a]]
        if flips[a]:
            M[:3, a] = -col
            M[:3, 3] += col * (n - 1)
            out = np.flip(out, axis=a)
        else:
            M[:3, a] = col
    return out, M, perm


def compare(label, path, arr, affine, zooms4=None, any_order=False):
    """`arr`: nibabel's scaled values (3-D or 4-D, time last); `affine`: its spatial affine."""
    frames = arr.shape[3] if arr.ndim == 4 else 1
    choices = [None] if frames == 1 else [0, frames - 1, "mip"]
    for choice in choices:
        ours, err = info(path, choice)
        tag = "%s frame %s" % (label, choice)
        if ours is None:
            fail("%s: seedlings-cli refused it: %s" % (tag, err))
            return
        if frames == 1:
            want = arr
        elif choice == "mip":
            want = np.nanmax(arr, axis=3)
        else:
            want = arr[..., choice]
        if want.ndim == 2:
            want = want[..., None]
        want, M, perm = reorder_to(ours["affine_ras"], affine, want)
        if want is None:
            fail("%s: no axis of ours matches nibabel's affine %s" % (tag, affine.tolist()))
            return
        if perm != [0, 1, 2] and not any_order:
            fail("%s: voxel axes reordered %s against nibabel" % (tag, perm))
        if list(ours["dims"]) != list(want.shape[:3]):
            fail("%s: dims %s, nibabel %s" % (tag, ours["dims"], list(want.shape[:3])))
            continue
        spacing = np.linalg.norm(M[:3, :3], axis=0)
        if not np.allclose(ours["spacing"], spacing, rtol=1e-5, atol=1e-5):
            fail("%s: spacing %s, nibabel %s" % (tag, ours["spacing"], spacing.tolist()))
        if not np.allclose(np.asarray(ours["affine_ras"]), M, rtol=1e-5, atol=1e-3):
            fail("%s: affine %s, nibabel %s" % (tag, ours["affine_ras"], M.round(4).tolist()))
        finite = want[np.isfinite(want)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
        scale = max(abs(lo), abs(hi), 1e-30)
        if not (close(ours["range"][0], lo, 1e-5 * scale) and close(ours["range"][1], hi, 1e-5 * scale)):
            fail("%s: range %s, nibabel [%g, %g]" % (tag, ours["range"], lo, hi))
        s, ws, sa, wsa = checksums(want)
        got = ours["checksum"]
        if not close(got["sum"], s, 1e-5 * sa + 1e-6) or not close(got["weighted_sum"], ws, 1e-5 * wsa + 1e-6):
            fail("%s: checksum %s, nibabel sum %r weighted %r" % (tag, got, s, ws))
        if ours["frames"]["count"] != frames:
            fail("%s: %d frames, nibabel %d" % (tag, ours["frames"]["count"], frames))
        if frames > 1 and zooms4 is not None and not close(ours["frames"]["spacing"], zooms4, 1e-5 * abs(zooms4)):
            fail("%s: frame spacing %r, nibabel %r" % (tag, ours["frames"]["spacing"], zooms4))
    checked.append(label)


def nibabel_image(path):
    """(scaled values with time last, spatial affine, 4th zoom, is MINC) or None if not an image."""
    try:
        img = nib.load(path)
        arr = np.asanyarray(img.dataobj)
    except Exception:
        return None
    if arr.ndim not in (3, 4) or not hasattr(img, "affine") or img.affine is None:
        return None
    arr = np.asarray(img.get_fdata(), dtype=np.float64)
    zooms = img.header.get_zooms() if hasattr(img.header, "get_zooms") else ()
    minc = isinstance(img, (nib.Minc1Image,)) or type(img).__name__.startswith("Minc")
    zoom4 = float(zooms[3]) if len(zooms) > 3 else None
    if minc and arr.ndim == 4:
        names = list(img.dataobj.minc_file._dim_names)
        t = names.index("time") if "time" in names else 0
        arr = np.moveaxis(arr, t, 3)
        # The time dimension's own step: nibabel's get_zooms() gives the spatial step there.
        zoom4 = float(getattr(img.dataobj.minc_file._dims[t], "step", zooms[t]))
    return arr, np.asarray(img.affine, dtype=np.float64), zoom4, minc


def lower_ext(path):
    name = os.path.basename(path).lower()
    for two in (".brik.gz", ".nii.gz", ".dcm.gz"):
        if name.endswith(two):
            return two
    return os.path.splitext(name)[1]


def corpus():
    for path in sorted(glob.glob(os.path.join(DATA, "*"))):
        if os.path.isdir(path):
            continue
        got = nibabel_image(path)
        if got is None:
            continue
        arr, affine, zoom4, minc = got
        ext = lower_ext(path)
        name = os.path.basename(path)
        if ext in REFUSED:
            code, _, err = cli(["info", path, "--json"])
            if code != 2 or REFUSED[ext] not in err:
                fail("%s: expected exit 2 naming %s, got exit %d: %s" % (name, REFUSED[ext], code, err.strip()))
            else:
                checked.append(name + " (refused: " + err.strip().split(": ", 1)[-1] + ")")
            continue
        compare(name, path, arr, affine, zoom4, any_order=minc)


def pairs(work):
    """nibabel's .hdr files with a made-up .img; nibabel-written pairs and NIfTI-2 files."""
    rng = np.random.default_rng(17)
    for hdr in ("analyze.hdr", "nifti1.hdr", "nifti2.hdr"):
        src = os.path.join(DATA, hdr)
        dst = os.path.join(work, hdr)
        shutil.copy(src, dst)
        img_path = dst[:-4] + ".img"
        if os.path.exists(img_path):
            os.remove(img_path)
        code, _, err = cli(["info", dst, "--json"])
        if code != 2 or ".img" not in err:
            fail("%s without its .img: expected exit 2 naming the .img, got %d: %s" % (hdr, code, err.strip()))
        lazy = nib.load(dst)
        h = lazy.header
        nbytes = int(np.prod(h.get_data_shape())) * h.get_data_dtype().itemsize
        with open(img_path, "wb") as f:  # the voxels start at the header's vox_offset in the .img too
            f.write(b"\0" * int(lazy.dataobj.offset) + rng.integers(0, 256, nbytes, dtype=np.uint8).tobytes())
        got = nibabel_image(dst)
        if got is None:
            fail("%s: nibabel cannot read it with a made-up .img" % hdr)
            continue
        compare(hdr + " + made-up .img", dst, *got[:3])
    base = nib.load(os.path.join(DATA, "example4d.nii.gz"))
    data = np.asanyarray(base.dataobj)
    made = {
        "nifti2_4d.nii.gz": nib.Nifti2Image(data, base.affine, nib.Nifti2Header.from_header(base.header)),
        "nifti2_3d.nii": nib.Nifti2Image(data[..., 1], base.affine),
        "nifti2_pair.hdr": nib.Nifti2Pair(data[..., 0], base.affine),
        "nifti1_pair.hdr": nib.Nifti1Pair(data, base.affine, base.header),
        "analyze_be.hdr": nib.AnalyzeImage(data[..., 0].astype(">i2"), base.affine),
    }
    scaled = nib.Nifti2Image((data[..., 0] * 0.5 + 3).astype(np.float32), base.affine)
    scaled.set_data_dtype(np.int16)  # nibabel picks scl_slope/scl_inter
    made["nifti2_scaled.nii"] = scaled
    scaled1 = nib.Nifti1Image((data * 0.25 - 7).astype(np.float32), base.affine)
    scaled1.set_data_dtype(np.int16)  # NIfTI-1 through ITK, 4-D and scaled
    made["nifti1_scaled_4d.nii.gz"] = scaled1
    for name, img in made.items():
        out = os.path.join(work, name)
        nib.save(img, out)
        got = nibabel_image(out)
        if got is None:
            fail("%s: nibabel cannot read what it wrote" % name)
            continue
        compare(name, out, *got[:3])


def dicom(work):
    """nibabel's uncompressed DICOM files, each given alone (its series is read from its folder)."""
    try:
        import pydicom
    except ImportError:
        print("note: python3-pydicom missing; DICOM files not compared")
        return
    for path in sorted(glob.glob(os.path.join(NICOM, "*.dcm"))):
        name = "nicom/" + os.path.basename(path)
        ds = pydicom.dcmread(path)
        if "PixelData" not in ds:
            continue
        # Alone in a folder, so that the oracle is this one slice.
        alone = os.path.join(work, "dicom_" + os.path.basename(path)[:-4])
        os.makedirs(alone, exist_ok=True)
        shutil.copy(path, alone)
        single = os.path.join(alone, os.path.basename(path))
        ours, err = info(single)
        if ours is None:
            checked.append(name + " (refused: " + err.split(": ", 1)[-1] + ")")
            continue
        px = ds.pixel_array.astype(np.float64)
        slope = float(getattr(ds, "RescaleSlope", 1) or 1)
        inter = float(getattr(ds, "RescaleIntercept", 0) or 0)
        values = (px * slope + inter).T[..., None]  # (columns, rows, 1): x fastest
        iop = [float(v) for v in ds.ImageOrientationPatient]
        ipp = [float(v) for v in ds.ImagePositionPatient]
        dr, dc = [float(v) for v in ds.PixelSpacing]  # row spacing, column spacing
        row, col = np.array(iop[:3]), np.array(iop[3:])
        lps = np.eye(4)
        lps[:3, 0] = row * dc
        lps[:3, 1] = col * dr
        lps[:3, 2] = np.cross(row, col) * float(getattr(ds, "SliceThickness", 1) or 1)
        lps[:3, 3] = ipp
        ras = np.diag([-1.0, -1.0, 1.0, 1.0]) @ lps
        ours_affine = np.asarray(ours["affine_ras"])
        ras[:3, 2] = ours_affine[:3, 2]  # one slice: its thickness is not part of the comparison
        compare(name, single, values, ras)


def main():
    global CLI
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    CLI = sys.argv[1]
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="nibabel_corpus_")
    os.makedirs(work, exist_ok=True)
    corpus()
    pairs(work)
    dicom(work)
    print("checked %d files:" % len(checked))
    for c in checked:
        print("  ", c)
    if failures:
        print("%d mismatches" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
