/* A measurement's fields, declared once (issue 32: "one output schema"): the name of its dataset,
 * where its value lies in the measuring module's record struct, its type and width, unit and
 * description. The output writer (create, append, reopen, a restart's seeding) loops over such a
 * table and knows nothing of the struct it describes; the module that measures owns the table
 * (analysis/sample.c's tb_sample_fields) and the reader of records looks its fields up in the same
 * table (tb_schema_find), so a new measurement is one member of the struct, one row of the table
 * and its computation.
 *
 * A row of the table says where a value lies in the record, as offsetof(struct, member):
 *   TB_FIELD_F64, TB_FIELD_LONG: width consecutive doubles or longs (1 to 32) -> /series/NAME,
 *     float64 or int64, one row per sample (rank 1 for width 1, else (samples, width));
 *   TB_FIELD_SLICES_I32, TB_FIELD_SLICES_F64: a pointer to nslices int32_t or doubles, one
 *     value per slice along the axis -> /profiles/NAME, (samples, nslices). */
#ifndef TUMBLE_IO_SCHEMA_H
#define TUMBLE_IO_SCHEMA_H

#include <stddef.h>

typedef enum tb_field_kind {
  TB_FIELD_F64,
  TB_FIELD_LONG,
  TB_FIELD_SLICES_I32,
  TB_FIELD_SLICES_F64,
} tb_field_kind;

enum { TB_FIELD_MAXWIDTH = 32 };

typedef struct tb_field {
  const char *name;     /* the dataset's name in its group */
  tb_field_kind kind;
  int width;            /* values per sample (series); 1 for per-slice fields */
  size_t offset;        /* offsetof the value (series) or of the pointer (per slice) */
  const char *unit;     /* the "unit" attribute: "m", "1", "grains", ... */
  const char *description;
} tb_field;

typedef struct tb_schema {
  const tb_field *fields;
  int n;
} tb_schema;

/* Whether a field is one value per slice (/profiles) rather than per sample (/series). */
static inline int tb_field_per_slice(const tb_field *f) {
  return f->kind == TB_FIELD_SLICES_I32 || f->kind == TB_FIELD_SLICES_F64;
}
/* "series/NAME" or "profiles/NAME" into buf. */
void tb_field_path(const tb_field *f, char *buf, size_t len);
/* The field named name (without its group), NULL if the schema has none. */
const tb_field *tb_schema_find(const tb_schema *s, const char *name);
/* 0 if the schema is well formed (names unique and non-empty, widths 1..TB_FIELD_MAXWIDTH, a unit
 * and a description each); -1 with the first fault in why otherwise. */
int tb_schema_check(const tb_schema *s, char *why, size_t len);

#endif
