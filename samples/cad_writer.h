// The sample programs' STEP writing and quiet OpenCASCADE (make_cad_samples, make_stress_parts).
#pragma once

#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_SequenceOfPrinters.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS_Shape.hxx>
#include <filesystem>

namespace crackmesh::samples {

// Writes `shape` as STEP in `unit` (MM, M, IN, ...); false when the transfer or write fails.
inline bool write_step(const TopoDS_Shape& shape, const std::filesystem::path& path, const char* unit = "MM") {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.unit", unit);
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone) return false;
  return writer.Write(path.string().c_str()) == IFSelect_RetDone;
}

// Without OpenCASCADE's transfer banners.
inline void silence_occt() {
  const Handle(Message_Messenger)& messenger = Message::DefaultMessenger();
  Message_SequenceOfPrinters printers = messenger->Printers();
  for (Message_SequenceOfPrinters::Iterator it(printers); it.More(); it.Next()) messenger->RemovePrinter(it.Value());
}

}  // namespace crackmesh::samples
