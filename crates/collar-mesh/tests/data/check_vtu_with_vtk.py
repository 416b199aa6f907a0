"""Reads .vtu files written by collar-mesh (e.g. by `cargo run --release -p collar-mesh --example
mesh_convert -- MESH /tmp/vtucheck/NAME.vtu`) with VTK's own reader (PyPI `vtk`) and compares the
cell volumes and scaled Jacobians with VTK's (vtkCellSizeFilter, vtkMeshQuality/Verdict).
Usage: python check_vtu_with_vtk.py [FOLDER]  (default /tmp/vtucheck)."""
import sys
import vtk, glob
for f in sorted(glob.glob((sys.argv[1] if len(sys.argv) > 1 else "/tmp/vtucheck") + "/*.vtu")):
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(f); r.Update()
    g = r.GetOutput()
    cs = vtk.vtkCellSizeFilter(); cs.SetInputData(g); cs.SetComputeArea(True); cs.SetComputeVolume(True); cs.Update()
    o = cs.GetOutput()
    vol = o.GetCellData().GetArray("Volume"); area = o.GetCellData().GetArray("Area")
    tv = sum(vol.GetValue(i) for i in range(vol.GetNumberOfTuples()))
    ta = sum(area.GetValue(i) for i in range(area.GetNumberOfTuples()))
    types = sorted(set(g.GetCellType(i) for i in range(g.GetNumberOfCells())))
    names = [g.GetFieldData().GetArrayName(i) for i in range(g.GetFieldData().GetNumberOfArrays())]
    cd = [g.GetCellData().GetArrayName(i) for i in range(g.GetCellData().GetNumberOfArrays())]
    neg = sum(1 for i in range(vol.GetNumberOfTuples()) if vol.GetValue(i) < 0)
    print(f.split('/')[-1], "pts", g.GetNumberOfPoints(), "cells", g.GetNumberOfCells(), "types", types, "vol %.15g" % tv, "area %.15g" % ta, "neg", neg, names, cd)
    if "volume" in cd:
        ours = g.GetCellData().GetArray("volume")
        d = max(abs(ours.GetValue(i) - vol.GetValue(i)) for i in range(vol.GetNumberOfTuples()))
        print("   max |our volume - VTK volume| = %.3g" % d)
    if "scaled_jacobian" in cd and all(t in (10,12,13,14) for t in types):
        mq = vtk.vtkMeshQuality(); mq.SetInputData(g); mq.SetTetQualityMeasureToScaledJacobian(); mq.SetHexQualityMeasureToScaledJacobian(); mq.SetWedgeQualityMeasureToScaledJacobian() if hasattr(mq,'SetWedgeQualityMeasureToScaledJacobian') else None; mq.Update()
        q = mq.GetOutput().GetCellData().GetArray("Quality"); ours = g.GetCellData().GetArray("scaled_jacobian")
        d = max(abs(ours.GetValue(i) - q.GetValue(i)) for i in range(q.GetNumberOfTuples()))
        print("   max |our scaled Jacobian - VTK's| = %.3g" % d, "ours min", min(ours.GetValue(i) for i in range(q.GetNumberOfTuples())), "vtk min", min(q.GetValue(i) for i in range(q.GetNumberOfTuples())))
