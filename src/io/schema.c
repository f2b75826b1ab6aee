/* A measurement's declared fields (schema.h): lookup and a check of the table itself. */
#include "tumble/io/schema.h"

#include <stdio.h>
#include <string.h>

void tb_field_path(const tb_field *f, char *buf, size_t len) {
  snprintf(buf, len, "%s/%s", tb_field_per_slice(f) ? "profiles" : "series", f->name);
}

const tb_field *tb_schema_find(const tb_schema *s, const char *name) {
  for (int k = 0; k < s->n; k++)
    if (strcmp(s->fields[k].name, name) == 0) return &s->fields[k];
  return NULL;
}

int tb_schema_check(const tb_schema *s, char *why, size_t len) {
  for (int k = 0; k < s->n; k++) {
    const tb_field *f = &s->fields[k];
    if (!f->name || !f->name[0] || strchr(f->name, '/'))
      return snprintf(why, len, "field %d: no name, or a name with '/'", k), -1;
    if (f->width < 1 || f->width > TB_FIELD_MAXWIDTH || (tb_field_per_slice(f) && f->width != 1))
      return snprintf(why, len, "field %s: width %d (1 to %d; 1 per slice)", f->name, f->width,
                      TB_FIELD_MAXWIDTH),
             -1;
    if (!f->unit || !f->unit[0] || !f->description || !f->description[0])
      return snprintf(why, len, "field %s: no unit or no description", f->name), -1;
    for (int j = 0; j < k; j++)
      if (strcmp(s->fields[j].name, f->name) == 0 &&
          tb_field_per_slice(&s->fields[j]) == tb_field_per_slice(f))
        return snprintf(why, len, "field %s declared twice", f->name), -1;
  }
  return 0;
}
