#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The peer figures of docs/benchmarks.md: VTK's vtkFixedPointVolumeRayCastMapper on a session.

Renders the session's volume with the session's transfer functions (opaque and translucent),
lights, material, image size, projection and step, and prints JSON:
  first_render_ms       first Render() of a new mapper (VTK computes its gradients and encodes
                        the volume there: what a user waits for, like Seedlings' sampler + cache)
  tf_change_ms          Render() after an opacity edit, per transfer function
Medians over --repeats. Run under Xvfb (VTK needs an X display for its window):
  xvfb-run -a scripts/bench_vtk.py assets/sessions/ch2.json --threads 2
Needs python3-vtk9 (scripts/install-deps.sh --bench). Uses Debian's /usr/bin/python3, where the
package installs VTK's bindings.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import vtk

ALIASES = {"ch2": "/usr/share/mricron/templates/ch2.nii.gz"}


def load_session(path):
    with open(path) as f:
        return json.load(f)


def volume_path(session, session_path):
    src = session["dataset"]["source"]
    if src in ALIASES:
        return ALIASES[src]
    if not os.path.isabs(src):
        src = os.path.join(os.path.dirname(os.path.abspath(session_path)), src)
    return src


def make_property(tf, shading, spacing_min, nudge=0.0):
    color = vtk.vtkColorTransferFunction()
    for p in tf["color"]:
        color.AddRGBPoint(p["value"], *p["rgb"])
    opacity = vtk.vtkPiecewiseFunction()
    for i, p in enumerate(tf["opacity"]):
        a = p["opacity"]
        if i == len(tf["opacity"]) - 1:
            a = max(0.0, a - nudge)  # the TF edit: the last point moves a little
        opacity.AddPoint(p["value"], a)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(spacing_min)  # Seedlings' opacity is per step of 1 voxel
    prop.SetInterpolationTypeToLinear()
    m = shading["material"]
    prop.ShadeOn()
    prop.SetAmbient(m["ambient"])
    prop.SetDiffuse(m["diffuse"])
    prop.SetSpecular(m["specular"])
    prop.SetSpecularPower(m["shininess"])
    return prop, opacity


def set_opacity(opacity, tf, nudge):
    opacity.RemoveAllPoints()
    for i, p in enumerate(tf["opacity"]):
        a = p["opacity"]
        if i == len(tf["opacity"]) - 1:
            a = max(0.0, a - nudge)
        opacity.AddPoint(p["value"], a)


def place_camera(renderer, session, image):
    """Seedlings' orbit camera (engine/render/camera.cpp) in VTK's terms."""
    cam = session["camera"]
    dims = image.GetDimensions()
    sp = image.GetSpacing()
    org = image.GetOrigin()
    lo = [org[a] - 0.5 * sp[a] for a in range(3)]
    hi = [org[a] + (dims[a] - 0.5) * sp[a] for a in range(3)]
    center = [0.5 * (lo[a] + hi[a]) for a in range(3)]
    radius = 0.5 * math.sqrt(sum((hi[a] - lo[a]) ** 2 for a in range(3)))
    az = math.radians(cam.get("azimuthDeg", 0.0))
    el = math.radians(max(-90.0, min(90.0, cam.get("elevationDeg", 0.0))))
    back = [math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)]
    right = [-math.cos(az), math.sin(az), 0.0]
    fwd = [-b for b in back]
    up = [right[1] * fwd[2] - right[2] * fwd[1], right[2] * fwd[0] - right[0] * fwd[2],
          right[0] * fwd[1] - right[1] * fwd[0]]
    c = renderer.GetActiveCamera()
    c.SetFocalPoint(*center)
    d = cam.get("distanceScale", 2.5) * radius
    c.SetPosition(*[center[a] + back[a] * d for a in range(3)])
    c.SetViewUp(*up)
    zoom = cam.get("zoom", 1.0)
    if cam.get("projection", "perspective") == "orthographic":
        c.ParallelProjectionOn()
        c.SetParallelScale(radius / zoom)
    else:
        c.SetViewAngle(cam.get("fovDeg", 30.0) / zoom)
    renderer.ResetCameraClippingRange()


def add_lights(renderer, shading):
    renderer.AutomaticLightCreationOff()
    renderer.RemoveAllLights()
    for l in shading["lights"]:
        light = vtk.vtkLight()
        light.SetLightTypeToCameraLight()  # directions in the view frame, as Seedlings states them
        d = l["directionView"]
        light.SetPosition(*d)
        light.SetFocalPoint(0, 0, 0)
        light.SetColor(*l["color"])
        light.SetIntensity(l["intensity"])
        renderer.AddLight(light)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("session")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5, help="first renders (new mappers) to time")
    ap.add_argument("--tf-repeats", type=int, default=15, help="TF-change renders per transfer function")
    ap.add_argument("--png", help="also write the active TF's image here (to check the view)")
    args = ap.parse_args()

    session = load_session(args.session)
    path = volume_path(session, args.session)
    vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(args.threads)
    vtk.vtkMultiThreader.SetGlobalDefaultNumberOfThreads(args.threads)

    t0 = time.perf_counter()
    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    read_ms = (time.perf_counter() - t0) * 1e3
    sp = image.GetSpacing()
    step_mm = session["sampling"]["stepVoxels"] * min(sp)

    cam = session["camera"]
    win = vtk.vtkRenderWindow()
    win.SetSize(cam["width"], cam["height"])
    win.SetOffScreenRendering(1)
    renderer = vtk.vtkRenderer()
    bg = session["shading"].get("background", [0, 0, 0])
    renderer.SetBackground(*bg)
    win.AddRenderer(renderer)
    add_lights(renderer, session["shading"])
    place_camera(renderer, session, image)
    win.Render()  # the window and its GL context exist before anything is timed

    tfs = session["transferFunctions"]
    names = [n for n in ("opaque", "translucent") if n in tfs] or [session["activeTransferFunction"]]
    active = session.get("activeTransferFunction", names[0])

    def new_volume(tf_name):
        mapper = vtk.vtkFixedPointVolumeRayCastMapper()
        mapper.SetInputData(image)
        mapper.SetNumberOfThreads(args.threads)
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetSampleDistance(step_mm)
        mapper.SetInteractiveSampleDistance(step_mm)
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
        prop, opacity = make_property(tfs[tf_name], session["shading"], min(sp))
        vol = vtk.vtkVolume()
        vol.SetMapper(mapper)
        vol.SetProperty(prop)
        return vol, opacity

    first = []
    for _ in range(max(1, args.repeats)):
        vol, _ = new_volume(active)
        renderer.AddVolume(vol)
        t = time.perf_counter()
        win.Render()
        first.append((time.perf_counter() - t) * 1e3)
        if args.png and len(first) == 1:
            grab = vtk.vtkWindowToImageFilter()
            grab.SetInput(win)
            grab.Update()
            out = vtk.vtkPNGWriter()
            out.SetFileName(args.png)
            out.SetInputConnection(grab.GetOutputPort())
            out.Write()
        renderer.RemoveVolume(vol)

    tf_change = {}
    for name in names:
        vol, opacity = new_volume(name)
        renderer.AddVolume(vol)
        win.Render()
        times = []
        for r in range(max(1, args.tf_repeats)):
            set_opacity(opacity, tfs[name], 1e-3 * (r % 2 + 1))
            t = time.perf_counter()
            win.Render()
            times.append((time.perf_counter() - t) * 1e3)
        tf_change[name] = statistics.median(times)
        renderer.RemoveVolume(vol)

    try:
        load = open("/proc/loadavg").read().split()[0]
    except OSError:
        load = None
    print(json.dumps({
        "peer": "VTK %s vtkFixedPointVolumeRayCastMapper" % vtk.vtkVersion.GetVTKVersion(),
        "volume": path, "dims": image.GetDimensions(), "spacing": sp,
        "width": cam["width"], "height": cam["height"], "step_mm": step_mm, "threads": args.threads,
        "read_ms": read_ms,
        "first_render_ms": statistics.median(first), "first_render_runs_ms": first,
        "tf_change_ms": tf_change, "load_average_1min": load,
    }, indent=2))


if __name__ == "__main__":
    sys.exit(main())
