// A small protobuf wire-format reader and the few Foxglove schemas the viewer draws.
//
// Hand-written so that the viewer needs no library: the bridge serves these files as they are. Only the fields
// the viewer uses are listed; every other field is skipped by its wire type, so a newer schema with more fields
// still decodes. Field numbers are those of bridge/proto/foxglove/*.proto (Foxglove's published schemas).
//
// Loaded with <script src> it defines window.DtrrtProto; under node it is a CommonJS module (for tests).
(function (root) {
  "use strict";

  const WIRE_VARINT = 0;
  const WIRE_FIXED64 = 1;
  const WIRE_LENGTH = 2;
  const WIRE_FIXED32 = 5;

  const TWO_POW_32 = 4294967296;
  const utf8 = new TextDecoder("utf-8");

  // Reads one message (or a sub-message: a window [pos, end) of the same bytes).
  class Reader {
    constructor(bytes, start, end, view) {
      this.buf = bytes;
      this.view = view || new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      this.pos = start || 0;
      this.end = end === undefined ? bytes.length : end;
    }

    done() {
      return this.pos >= this.end;
    }

    need(n) {
      if (this.pos + n > this.end) throw new Error("protobuf: truncated at byte " + this.pos);
    }

    // A varint as two unsigned 32-bit halves, so that 64-bit values (negative int32s are sign-extended to ten
    // bytes) keep their low bits exactly.
    varintParts() {
      let lo = 0;
      let hi = 0;
      for (let i = 0; i < 10; i++) {
        this.need(1);
        const b = this.buf[this.pos++];
        const bits = b & 0x7f;
        if (i < 4) lo |= bits << (7 * i);
        else if (i === 4) {
          lo |= (bits & 0x0f) << 28;
          hi = bits >> 4;
        } else hi |= bits << (7 * i - 32);
        if ((b & 0x80) === 0) return [lo >>> 0, hi >>> 0];
      }
      throw new Error("protobuf: varint longer than 10 bytes");
    }

    uint64() {
      const [lo, hi] = this.varintParts();
      return hi * TWO_POW_32 + lo;
    }

    int64() {
      const [lo, hi] = this.varintParts();
      return (hi | 0) * TWO_POW_32 + lo;
    }

    int32() {
      return this.varintParts()[0] | 0;
    }

    bool() {
      const [lo, hi] = this.varintParts();
      return lo !== 0 || hi !== 0;
    }

    double() {
      this.need(8);
      const v = this.view.getFloat64(this.pos, true);
      this.pos += 8;
      return v;
    }

    float() {
      this.need(4);
      const v = this.view.getFloat32(this.pos, true);
      this.pos += 4;
      return v;
    }

    fixed32() {
      this.need(4);
      const v = this.view.getUint32(this.pos, true);
      this.pos += 4;
      return v;
    }

    // The [start, end) of a length-delimited field, which the reader then steps over.
    lengthDelimited() {
      const len = this.uint64();
      this.need(len);
      const start = this.pos;
      this.pos += len;
      return [start, this.pos];
    }

    bytes() {
      const [s, e] = this.lengthDelimited();
      return this.buf.subarray(s, e); // a view, not a copy: a map's cells are read once into an image
    }

    string() {
      return utf8.decode(this.bytes());
    }

    sub() {
      const [s, e] = this.lengthDelimited();
      return new Reader(this.buf, s, e, this.view);
    }

    skip(wire) {
      switch (wire) {
        case WIRE_VARINT:
          this.varintParts();
          return;
        case WIRE_FIXED64:
          this.need(8);
          this.pos += 8;
          return;
        case WIRE_LENGTH:
          this.lengthDelimited();
          return;
        case WIRE_FIXED32:
          this.need(4);
          this.pos += 4;
          return;
        default: // groups (3, 4) are not used by proto3 schemas
          throw new Error("protobuf: unsupported wire type " + wire + " at byte " + this.pos);
      }
    }
  }

  // Scalar kinds: the wire type each is written with and how to read one value.
  const SCALARS = {
    double: { wire: WIRE_FIXED64, read: (r) => r.double(), zero: 0 },
    float: { wire: WIRE_FIXED32, read: (r) => r.float(), zero: 0 },
    fixed32: { wire: WIRE_FIXED32, read: (r) => r.fixed32(), zero: 0 },
    int32: { wire: WIRE_VARINT, read: (r) => r.int32(), zero: 0 }, // also enums
    int64: { wire: WIRE_VARINT, read: (r) => r.int64(), zero: 0 },
    uint32: { wire: WIRE_VARINT, read: (r) => r.uint64(), zero: 0 },
    bool: { wire: WIRE_VARINT, read: (r) => r.bool(), zero: false },
    string: { wire: WIRE_LENGTH, read: (r) => r.string(), zero: "" },
    bytes: { wire: WIRE_LENGTH, read: (r) => r.bytes(), zero: null },
  };

  // A message schema: { name: [fieldNumber, kind, "repeated"?] }, where kind is a scalar name or another schema.
  // An unset sub-message decodes as null; an unset scalar as proto3's zero value; an unset repeated field as [].
  function message(typeName, fields) {
    const byNumber = new Map();
    for (const [name, spec] of Object.entries(fields)) {
      const [number, kind, label] = spec;
      byNumber.set(number, { name, kind, repeated: label === "repeated" });
    }
    return { typeName, fields, byNumber };
  }

  function zeroOf(field) {
    if (field.repeated) return [];
    return typeof field.kind === "string" ? SCALARS[field.kind].zero : null;
  }

  function decodeWith(schema, reader) {
    const out = {};
    for (const field of schema.byNumber.values()) out[field.name] = zeroOf(field);
    while (!reader.done()) {
      const tag = reader.uint64();
      const number = Math.floor(tag / 8);
      const wire = tag % 8;
      const field = schema.byNumber.get(number);
      if (!field || !readField(field, wire, reader, out)) reader.skip(wire);
    }
    return out;
  }

  // Reads one occurrence of a known field; false if its wire type is not the expected one (then it is skipped).
  function readField(field, wire, reader, out) {
    if (typeof field.kind !== "string") {
      if (wire !== WIRE_LENGTH) return false;
      const value = decodeWith(field.kind, reader.sub());
      if (field.repeated) out[field.name].push(value);
      else out[field.name] = value;
      return true;
    }
    const scalar = SCALARS[field.kind];
    if (wire === scalar.wire) {
      const value = scalar.read(reader);
      if (field.repeated) out[field.name].push(value);
      else out[field.name] = value;
      return true;
    }
    // Packed repeated numbers (proto3's default for repeated scalars): one length-delimited run of values.
    if (field.repeated && wire === WIRE_LENGTH && scalar.wire !== WIRE_LENGTH) {
      const run = reader.sub();
      const list = out[field.name];
      while (!run.done()) list.push(scalar.read(run));
      return true;
    }
    return false;
  }

  // google/protobuf: timestamp.proto, duration.proto
  const Timestamp = message("google.protobuf.Timestamp", { seconds: [1, "int64"], nanos: [2, "int32"] });

  // foxglove/*.proto
  const Vector2 = message("foxglove.Vector2", { x: [1, "double"], y: [2, "double"] });
  const Vector3 = message("foxglove.Vector3", { x: [1, "double"], y: [2, "double"], z: [3, "double"] });
  const Point3 = message("foxglove.Point3", { x: [1, "double"], y: [2, "double"], z: [3, "double"] });
  const Quaternion = message("foxglove.Quaternion", {
    x: [1, "double"],
    y: [2, "double"],
    z: [3, "double"],
    w: [4, "double"],
  });
  const Color = message("foxglove.Color", { r: [1, "double"], g: [2, "double"], b: [3, "double"], a: [4, "double"] });
  const Pose = message("foxglove.Pose", { position: [1, Vector3], orientation: [2, Quaternion] });

  const NumericType = { UNKNOWN: 0, UINT8: 1, INT8: 2, UINT16: 3, INT16: 4, UINT32: 5, INT32: 6, FLOAT32: 7, FLOAT64: 8 };
  const PackedElementField = message("foxglove.PackedElementField", {
    name: [1, "string"],
    offset: [2, "fixed32"],
    type: [3, "int32"],
  });
  const Grid = message("foxglove.Grid", {
    timestamp: [1, Timestamp],
    frame_id: [2, "string"],
    pose: [3, Pose],
    column_count: [4, "fixed32"],
    cell_size: [5, Vector2],
    row_stride: [6, "fixed32"],
    cell_stride: [7, "fixed32"],
    fields: [8, PackedElementField, "repeated"],
    data: [9, "bytes"],
  });

  const FrameTransform = message("foxglove.FrameTransform", {
    timestamp: [1, Timestamp],
    parent_frame_id: [2, "string"],
    child_frame_id: [3, "string"],
    translation: [4, Vector3],
    rotation: [5, Quaternion],
  });
  const PoseInFrame = message("foxglove.PoseInFrame", {
    timestamp: [1, Timestamp],
    frame_id: [2, "string"],
    pose: [3, Pose],
  });
  const PosesInFrame = message("foxglove.PosesInFrame", {
    timestamp: [1, Timestamp],
    frame_id: [2, "string"],
    poses: [3, Pose, "repeated"],
  });

  const LineType = { LINE_STRIP: 0, LINE_LOOP: 1, LINE_LIST: 2 };
  const LinePrimitive = message("foxglove.LinePrimitive", {
    type: [1, "int32"],
    pose: [2, Pose],
    thickness: [3, "double"],
    scale_invariant: [4, "bool"],
    points: [5, Point3, "repeated"],
    color: [6, Color],
    indices: [8, "fixed32", "repeated"],
  });
  const SceneEntity = message("foxglove.SceneEntity", {
    timestamp: [1, Timestamp],
    frame_id: [2, "string"],
    id: [3, "string"],
    lines: [11, LinePrimitive, "repeated"],
  });
  const DeletionType = { MATCHING_ID: 0, ALL: 1 };
  const SceneEntityDeletion = message("foxglove.SceneEntityDeletion", {
    timestamp: [1, Timestamp],
    type: [2, "int32"],
    id: [3, "string"],
  });
  const SceneUpdate = message("foxglove.SceneUpdate", {
    deletions: [1, SceneEntityDeletion, "repeated"],
    entities: [2, SceneEntity, "repeated"],
  });

  const LaserScan = message("foxglove.LaserScan", {
    timestamp: [1, Timestamp],
    frame_id: [2, "string"],
    pose: [3, Pose],
    start_angle: [4, "double"],
    end_angle: [5, "double"],
    ranges: [6, "double", "repeated"],
  });

  const schemas = {
    Timestamp,
    Vector2,
    Vector3,
    Point3,
    Quaternion,
    Color,
    Pose,
    PackedElementField,
    Grid,
    FrameTransform,
    PoseInFrame,
    PosesInFrame,
    LinePrimitive,
    SceneEntity,
    SceneEntityDeletion,
    SceneUpdate,
    LaserScan,
  };

  // Decodes a whole payload (a Uint8Array) with a schema of `schemas` (or its name, e.g. "foxglove.Grid").
  function decode(schemaOrName, bytes) {
    const schema = typeof schemaOrName === "string" ? byTypeName[schemaOrName] : schemaOrName;
    if (!schema) throw new Error("protobuf: no decoder for " + schemaOrName);
    return decodeWith(schema, new Reader(bytes));
  }
  const byTypeName = {};
  for (const s of Object.values(schemas)) byTypeName[s.typeName] = s;

  // The heading of a quaternion about z; null (an unset orientation) reads as the identity.
  function yawOf(q) {
    if (!q) return 0;
    return Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
  }

  // A Pose (or null) as the planar pose {x, y, theta} the viewer works with.
  function pose2d(pose) {
    if (!pose) return { x: 0, y: 0, theta: 0 };
    const p = pose.position;
    return { x: p ? p.x : 0, y: p ? p.y : 0, theta: pose.orientation ? yawOf(pose.orientation) : 0 };
  }

  const api = { Reader, decode, schemas, yawOf, pose2d, NumericType, LineType, DeletionType };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else root.DtrrtProto = api;
})(typeof window !== "undefined" ? window : globalThis);
