#pragma once
/// \file program.hpp
/// Straight-line programs: the traced graph with named input and output arrays, their
/// operation counts, numeric evaluation, and printing as C99, IEC 61131-3 Structured Text and
/// Octave/MATLAB.
///
/// A program is printed in node order (operands before results). Only nodes that an output
/// depends on are printed. A result used more than once, or an output, gets a temporary
/// (t1, t2, ...); a result used once is written inline into its user while the expression stays
/// short. Operation counts are taken over the printed nodes, so they are the operations the
/// generated code executes: add (+, - and sign changes), mul, div, and function calls (sin, cos,
/// sqrt, atan2, sign).

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "loopdyn/codegen/expr.hpp"

namespace loopdyn::codegen {

struct OpCount {
  int add = 0, mul = 0, div = 0, fcn = 0;
  int sin = 0, cos = 0, sqrt = 0, atan2 = 0, sign = 0, pow = 0;  ///< the function calls by kind
  int add_mul() const { return add + mul; }
  int total() const { return add + mul + div + fcn; }
};

/// A named array of a program's interface. Matrices (cols > 1) are row-major.
struct ArraySpec {
  std::string name;
  int rows = 0, cols = 1;
  std::string doc;  ///< one line: meaning, order, units
  int size() const { return rows * cols; }
};

struct Program {
  std::string function;           ///< e.g. "feedforward" (the generated name is <id>_<function>)
  std::string doc;                ///< what it computes, one paragraph
  std::vector<ArraySpec> inputs;  ///< the graph's input arrays, in order
  std::vector<ArraySpec> outputs;
  std::vector<std::vector<int>> output_nodes;  ///< per output, size() node ids (row-major)
  std::shared_ptr<const Graph> graph;
};

OpCount count_ops(const Program& p);

/// Evaluates the program in double precision (inputs in the order of p.inputs); returns the
/// outputs in the order of p.outputs.
std::vector<std::vector<double>> evaluate(const Program& p, const std::vector<std::vector<double>>& inputs);

/// The program evaluated in single precision, as the --real32 code computes (every constant,
/// input and operation rounded to float; sin, cos, sqrt, atan2 of float).
std::vector<std::vector<double>> evaluate_float(const Program& p, const std::vector<std::vector<double>>& inputs);

/// The status of generated code: the C functions' return value, the ST blocks' STATUS output
/// (VALID = STATUS 0). On a non-zero status every output is 0. The checks, in the order the code
/// runs them:
///   NonFiniteInput (1): an input the function reads is NaN or infinite (checked first);
///   NoClosure (2): a loop cannot close at this input (a circle intersection's discriminant is
///     negative): the pose is outside the loop's workspace;
///   Singular (3): at or near a singular pose (a dead point of a loop): a discriminant below
///     singular_bound(Discriminant) times its scale at the reference, or the implicit
///     formulation's det J_u below singular_bound(Determinant) times its value at the reference.
///     Both measure how far the pose is from the singularity relative to the mechanism (the
///     discriminant grows with the square of that distance, the determinant linearly), so the
///     bounds are one bound, 1e-6 (double) or 1e-3 (single precision), on that distance;
///   NonFiniteResult (4): a result overflowed (e.g. huge velocities);
///   SpringStroke (5): a gas spring has no gas volume left at this pose (beyond its stroke).
/// Each check of a traced value runs right after the value is computed, before any operation
/// that depends on it, so the code never takes the root of a negative number or divides by zero.
enum class Status : int {
  Valid = 0,
  NonFiniteInput = 1,
  NoClosure = 2,
  Singular = 3,
  NonFiniteResult = 4,
  SpringStroke = 5
};

/// "valid", "non-finite input", "loop cannot close", "singular pose", "non-finite result",
/// "gas spring beyond its stroke".
const char* status_name(Status s);

/// The relative bound of a guard of the given kind (1e-12 / 1e-6 for a discriminant, 1e-6 / 1e-3
/// for a determinant, in double / single precision).
double singular_bound(Guard::Kind kind, bool real32);

/// The outputs and status of a program as the generated code computes them.
struct CheckedResult {
  Status status = Status::Valid;
  std::vector<std::vector<double>> outputs;  ///< all 0 unless status is Valid
};

/// The program evaluated with the generated code's checks (in double, or in single precision as
/// the --real32 code when `real32`).
CheckedResult evaluate_checked(const Program& p, const std::vector<std::vector<double>>& inputs, bool real32 = false);

/// Random inputs of a program (one vector per input array, in the order of p.inputs).
using InputSampler = std::function<std::vector<std::vector<double>>(std::mt19937_64&)>;

/// The error of single-precision code against double.
struct PrecisionReport {
  int samples = 0;           ///< input sets with a finite double result (others are skipped)
  double max_relative = 0;   ///< max |float - double| / (largest |output| of that array)
  double mean_relative = 0;  ///< the mean of the same
};

/// evaluate_float against evaluate at `samples` input sets from `sample` (engine seeded with
/// `seed`): each error relative to the largest |value| of its output array over the samples (so
/// that outputs passing through zero do not dominate).
PrecisionReport float32_error(const Program& p, const InputSampler& sample, int samples = 200, std::uint64_t seed = 1);

struct EmitOptions {
  std::string id;                           ///< prefix of the generated names (a C and IEC identifier)
  bool real32 = false;                      ///< float / REAL instead of double / LREAL
  std::string banner;                       ///< comment lines at the top (model, version, base-parameter order)
  std::string command = "loopdyn codegen";  ///< what generated it (constant arrays: the first line)
};

/// The first line of every generated file (also how loopdyn recognises its own files): "Generated
/// by loopdyn VERSION (COMMAND); do not edit, regenerate instead."
std::string generated_marker(const std::string& command = "loopdyn codegen");

/// C99: header (<id>_<function>.h) and source (<id>_<function>.c).
std::string emit_c_header(const Program& p, const EmitOptions& o);
std::string emit_c_source(const Program& p, const EmitOptions& o);
/// IEC 61131-3 (3rd edition) Structured Text: FUNCTION_BLOCK FB_<ID>_<FUNCTION>. Its interface
/// arrays have named types (st_type_of), declared by emit_st_types (<id>_types.st); an array of
/// one element is a scalar (LREAL / REAL), indexed nowhere.
std::string emit_st(const Program& p, const EmitOptions& o);

/// A named array type of the ST and PLCopen interfaces.
struct StType {
  std::string name;  ///< e.g. T_KR700PA_XB, T_KR700PA_VEC6, T_KR700PA_MAT6X13
  std::string spec;  ///< ARRAY[1..6] OF LREAL, ARRAY[1..6, 1..13] OF LREAL
  int rows = 0, cols = 1;
};

/// The ST type of an interface array of code `id`: LREAL (REAL) for one element, else
/// T_<ID>_XB for the base parameters xb, T_<ID>_VEC<n> for a vector, T_<ID>_MAT<r>X<c> for a matrix.
std::string st_type_of(const std::string& id, const ArraySpec& a, bool real32);

/// The named types of the programs' interfaces, each once (T_<ID>_XB first when xb occurs).
std::vector<StType> st_types(const std::vector<Program>& programs, const std::string& id, bool real32);

/// <id>_types.st: one TYPE ... END_TYPE block declaring st_types(programs), the banner of `o` on top.
std::string emit_st_types(const std::vector<Program>& programs, const EmitOptions& o);
/// PLCopen XML (TC6-XML 2.01, namespace http://www.plcopen.org/xml/tc6_0201): one project
/// <id>.xml holding every program as a function block FB_<ID>_<FUNCTION> with its interface
/// (inputVars, outputVars, tempVars) and its Structured Text body (the body of emit_st), each with
/// its banner as documentation; and for each input array shared by the programs' xb a data type
/// T_<ID>_XB (ARRAY[1..n] OF LREAL or REAL) documented with the base-parameter order. `banners`:
/// one per program (documentation; empty: none); `xb_doc`: the base-parameter order, one line
/// per entry; `creation_time`: the fileHeader's creationDateTime (xsd:dateTime, e.g.
/// 2026-12-17T12:00:00). Valid against the schema (tests: xmllint --schema).
/// With `xb_values` (one per xb_doc entry, finite), the project's instances hold them as the
/// constant global <ID>_XB (type T_<ID>_XB; a scalar for one entry) of resource RES_<ID> in
/// configuration CFG_<ID>, documented with `xb_banner` and the order; without, no configuration.
std::string emit_plcopen(const std::vector<Program>& programs, const std::vector<std::string>& banners,
                         const std::vector<std::string>& xb_doc, const EmitOptions& o, const std::string& creation_time,
                         const std::vector<double>& xb_values = {}, const std::string& xb_banner = "");
/// Octave/MATLAB function file <id>_<function>.m.
std::string emit_octave(const Program& p, const EmitOptions& o);

/// A constant array for the generated code, e.g. identified base parameters xb: one value per
/// entry with a comment each (`entry_docs`, same length), the banner of `o` on top.
///   C99: a header defining ID_NAME_COUNT and `static const double ID_NAME[]` (float with real32);
///   IEC 61131-3: CONFIGURATION CFG_ID_NAME with RESOURCE RES_ID_NAME holding VAR_GLOBAL CONSTANT
///   ID_NAME : T_ID_NAME := [...]; END_VAR (the type of emit_st_types for NAME xb; LREAL / REAL
///   for one value), and a PROGRAM PRG_ID_NAME reading it (a resource needs a program instance).
/// `name` is appended to o.id ("xb" -> kr700pa_xb); values must be finite (std::invalid_argument).
std::string emit_c_constant_array(const std::string& name, const std::vector<double>& values,
                                  const std::vector<std::string>& entry_docs, const EmitOptions& o);
std::string emit_st_constant_array(const std::string& name, const std::vector<double>& values,
                                   const std::vector<std::string>& entry_docs, const EmitOptions& o);

/// Whether `id` can name generated code: [A-Za-z][A-Za-z0-9_]*, no "__", no trailing "_"
/// (IEC 61131-3 identifiers), not longer than 40 characters. Returns the reason, or "".
std::string identifier_problem(const std::string& id);

}  // namespace loopdyn::codegen
