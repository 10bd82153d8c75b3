/* The scalar explorer's frontier expansion, compiled: optional, see _explore_scalar.py.
 *
 * An Expander holds one field width's successor rules as machine words and the visited set as an
 * open-addressing hash table of packed codes. Its expand() method does what the pure-Python
 * reference _explore_scalar._expand_block does, in the same order and with the same effects on the
 * caller's lists (codes and enabled sets appended as Python ints equal to the reference's), only
 * on words instead of Python ints: a code of nbytes bytes is nw little-endian uint64 words, and
 *   - the successor by t is  c + delta_t  (mod 2**(64 nw): no count underflows or overflows its
 *     field, see the module docstring of _explore_scalar, so the value is exact);
 *   - t has its input tokens iff  (c + add_t) & G == G, and room for its outputs iff
 *     (upper_t - c) & G == G  (only the bits of the fields matter, so modular words agree with
 *     Python's unbounded ints).
 * No numpy; CPython's int <-> bytes conversion only (public API from 3.13, the long-standing
 * _PyLong_{As,From}ByteArray before). Bad arguments raise; the caller falls back on ImportError.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <string.h>

typedef struct {
    PyObject_HEAD
    Py_ssize_t nbytes, nw, ne, n_t;     /* code bytes, code words, mask words, transitions */
    uint64_t *guard;                    /* nw */
    uint64_t *delta, *add, *upper;      /* n_t x nw */
    uint64_t *keep;                     /* n_t x ne: enabled bits a firing of t leaves untested */
    unsigned char *capped;              /* n_t: the transition has a capacity side */
    Py_ssize_t *rt_ptr;                 /* n_t + 1: re-tests of t are rt[rt_ptr[t]:rt_ptr[t+1]] */
    int32_t *rt;
    PyObject **t_obj;                   /* n_t Python ints 0 .. n_t - 1 */
    /* the visited set: provisional id per slot (-1 empty), the slot's code */
    uint64_t *keys;
    Py_ssize_t *ids;
    Py_ssize_t cap, count;
} Expander;

static int
to_words(PyObject *v, uint64_t *w, Py_ssize_t nwords)
{
    if (!PyLong_Check(v)) {
        PyErr_SetString(PyExc_TypeError, "Expander: a code or mask is not an int");
        return -1;
    }
#if PY_VERSION_HEX >= 0x030D0000
    Py_ssize_t n = PyLong_AsNativeBytes(v, w, nwords * 8, Py_ASNATIVEBYTES_LITTLE_ENDIAN
                                        | Py_ASNATIVEBYTES_UNSIGNED_BUFFER | Py_ASNATIVEBYTES_REJECT_NEGATIVE);
    if (n < 0) {
        if (PyErr_ExceptionMatches(PyExc_ValueError)) {  /* a negative int: OverflowError, as before 3.13 */
            PyErr_Clear();
            PyErr_SetString(PyExc_OverflowError, "can't convert negative int to unsigned");
        }
        return -1;
    }
    if (n > nwords * 8) {
        PyErr_SetString(PyExc_OverflowError, "Expander: a code or mask is wider than its words");
        return -1;
    }
    return 0;
#else
    return _PyLong_AsByteArray((PyLongObject *)v, (unsigned char *)w, (size_t)nwords * 8, 1, 0);
#endif
}

static PyObject *
from_words(const uint64_t *w, Py_ssize_t nwords)
{
#if PY_VERSION_HEX >= 0x030D0000
    return PyLong_FromUnsignedNativeBytes(w, nwords * 8, Py_ASNATIVEBYTES_LITTLE_ENDIAN);
#else
    return _PyLong_FromByteArray((const unsigned char *)w, (size_t)nwords * 8, 1, 0);
#endif
}

static inline uint64_t
hash_words(const uint64_t *w, Py_ssize_t n)
{
    uint64_t h = 0x243F6A8885A308D3ull;
    for (Py_ssize_t i = 0; i < n; i++) {
        h = (h ^ w[i]) * 0x9E3779B97F4A7C15ull;
        h ^= h >> 31;
    }
    return h;
}

/* The slot of code w: its id there, or the empty slot where it would go (*id = -1). */
static inline Py_ssize_t
find(const Expander *x, const uint64_t *w, Py_ssize_t *id)
{
    Py_ssize_t mask = x->cap - 1, s = (Py_ssize_t)(hash_words(w, x->nw) & (uint64_t)mask);
    for (;; s = (s + 1) & mask) {
        Py_ssize_t v = x->ids[s];
        if (v < 0 || memcmp(x->keys + s * x->nw, w, (size_t)x->nw * 8) == 0) {
            *id = v;
            return s;
        }
    }
}

static int
grow(Expander *x, Py_ssize_t cap)
{
    uint64_t *old_keys = x->keys;
    Py_ssize_t *old_ids = x->ids, old_cap = x->cap;
    x->keys = PyMem_Malloc((size_t)(cap * x->nw) * 8 + 8);
    x->ids = PyMem_Malloc((size_t)cap * sizeof(Py_ssize_t));
    if (x->keys == NULL || x->ids == NULL) {
        PyMem_Free(x->keys);
        PyMem_Free(x->ids);
        x->keys = old_keys;
        x->ids = old_ids;
        PyErr_NoMemory();
        return -1;
    }
    x->cap = cap;
    for (Py_ssize_t s = 0; s < cap; s++)
        x->ids[s] = -1;
    for (Py_ssize_t s = 0; s < old_cap; s++) {
        if (old_ids[s] >= 0) {
            Py_ssize_t id, t = find(x, old_keys + s * x->nw, &id);
            memcpy(x->keys + t * x->nw, old_keys + s * x->nw, (size_t)x->nw * 8);
            x->ids[t] = old_ids[s];
        }
    }
    PyMem_Free(old_keys);
    PyMem_Free(old_ids);
    return 0;
}

static int
insert(Expander *x, Py_ssize_t slot, const uint64_t *w, Py_ssize_t id)
{
    memcpy(x->keys + slot * x->nw, w, (size_t)x->nw * 8);
    x->ids[slot] = id;
    if (++x->count * 2 > x->cap)
        return grow(x, x->cap * 2);
    return 0;
}

/* Copy a bytes argument of exactly n bytes into fresh memory. */
static void *
copy_bytes(PyObject *b, Py_ssize_t n, const char *name)
{
    if (!PyBytes_Check(b) || PyBytes_GET_SIZE(b) != n) {
        PyErr_Format(PyExc_ValueError, "Expander: %s must be %zd bytes", name, n);
        return NULL;
    }
    void *p = PyMem_Malloc((size_t)n + 8);
    if (p == NULL)
        return PyErr_NoMemory();
    memcpy(p, PyBytes_AS_STRING(b), (size_t)n);
    return p;
}

static void
Expander_dealloc(Expander *x)
{
    PyMem_Free(x->guard);
    PyMem_Free(x->delta);
    PyMem_Free(x->add);
    PyMem_Free(x->upper);
    PyMem_Free(x->keep);
    PyMem_Free(x->capped);
    PyMem_Free(x->rt_ptr);
    PyMem_Free(x->rt);
    if (x->t_obj != NULL)
        for (Py_ssize_t t = 0; t < x->n_t; t++)
            Py_XDECREF(x->t_obj[t]);
    PyMem_Free(x->t_obj);
    PyMem_Free(x->keys);
    PyMem_Free(x->ids);
    Py_TYPE(x)->tp_free((PyObject *)x);
}

/* Expander(nbytes, n_t, guard, delta, add, upper, capped, keep, rt_ptr, rt): words little-endian. */
static int
Expander_init(Expander *x, PyObject *args, PyObject *kwds)
{
    Py_ssize_t nbytes, n_t;
    PyObject *guard, *delta, *add, *upper, *capped, *keep, *rt_ptr, *rt;
    if (kwds != NULL && PyDict_GET_SIZE(kwds)) {
        PyErr_SetString(PyExc_TypeError, "Expander takes positional arguments only");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "nnSSSSSSSS", &nbytes, &n_t, &guard, &delta, &add, &upper, &capped, &keep,
                          &rt_ptr, &rt))
        return -1;
    if (x->guard != NULL) {
        PyErr_SetString(PyExc_TypeError, "Expander: already initialised");
        return -1;
    }
    if (nbytes < 1 || n_t < 0) {
        PyErr_SetString(PyExc_ValueError, "Expander: needs nbytes >= 1 and n_t >= 0");
        return -1;
    }
    x->nbytes = nbytes;
    x->nw = (nbytes + 7) / 8;
    x->ne = n_t > 0 ? (n_t + 63) / 64 : 1;
    x->n_t = n_t;
    Py_ssize_t nw = x->nw, ne = x->ne;
    if (!(x->guard = copy_bytes(guard, nw * 8, "guard")) || !(x->delta = copy_bytes(delta, n_t * nw * 8, "delta"))
        || !(x->add = copy_bytes(add, n_t * nw * 8, "add")) || !(x->upper = copy_bytes(upper, n_t * nw * 8, "upper"))
        || !(x->capped = copy_bytes(capped, n_t, "capped")) || !(x->keep = copy_bytes(keep, n_t * ne * 8, "keep"))
        || !(x->rt_ptr = copy_bytes(rt_ptr, (n_t + 1) * 8, "rt_ptr")))
        return -1;
    Py_ssize_t n_rt = x->rt_ptr[n_t];
    if (x->rt_ptr[0] != 0 || n_rt < 0 || !(x->rt = copy_bytes(rt, n_rt * 4, "rt")))
        return PyErr_Occurred() ? -1 : (PyErr_SetString(PyExc_ValueError, "Expander: bad rt_ptr"), -1);
    for (Py_ssize_t t = 0; t < n_t; t++) {
        if (x->rt_ptr[t] > x->rt_ptr[t + 1]) {
            PyErr_SetString(PyExc_ValueError, "Expander: rt_ptr is not increasing");
            return -1;
        }
    }
    for (Py_ssize_t i = 0; i < n_rt; i++) {
        if (x->rt[i] < 0 || x->rt[i] >= n_t) {
            PyErr_SetString(PyExc_ValueError, "Expander: a re-test names no transition");
            return -1;
        }
    }
    x->t_obj = PyMem_Calloc((size_t)(n_t > 0 ? n_t : 1), sizeof(PyObject *));
    if (x->t_obj == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t t = 0; t < n_t; t++)
        if ((x->t_obj[t] = PyLong_FromSsize_t(t)) == NULL)
            return -1;
    x->cap = 0;
    x->count = 0;
    return grow(x, 1024);
}

/* rebuild(codes): the visited set becomes {codes[i]: i}. */
static PyObject *
Expander_rebuild(Expander *x, PyObject *codes)
{
    if (x->ids == NULL) {
        PyErr_SetString(PyExc_TypeError, "Expander: not initialised");
        return NULL;
    }
    if (!PyList_CheckExact(codes)) {
        PyErr_SetString(PyExc_TypeError, "Expander.rebuild: codes must be a list");
        return NULL;
    }
    Py_ssize_t n = PyList_GET_SIZE(codes), cap = 1024;
    while (cap < 2 * n + 2)
        cap *= 2;
    x->count = 0;
    for (Py_ssize_t s = 0; s < x->cap; s++)
        x->ids[s] = -1;
    if (cap > x->cap && grow(x, cap) < 0)
        return NULL;
    uint64_t w[x->nw];
    for (Py_ssize_t i = 0; i < n; i++) {
        Py_ssize_t id;
        if (to_words(PyList_GET_ITEM(codes, i), w, x->nw) < 0)
            return NULL;
        Py_ssize_t s = find(x, w, &id);
        if (id >= 0) {
            PyErr_SetString(PyExc_ValueError, "Expander.rebuild: a code occurs twice");
            return NULL;
        }
        if (insert(x, s, w, i) < 0)
            return NULL;
    }
    Py_RETURN_NONE;
}

/* x = a + b (mod 2**(64 n)) */
static inline void
add_words(uint64_t *x, const uint64_t *a, const uint64_t *b, Py_ssize_t n)
{
    uint64_t carry = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        uint64_t s = a[i] + b[i];
        uint64_t c1 = s < a[i];
        x[i] = s + carry;
        carry = c1 | (x[i] < s);
    }
}

/* (a + b) & g == g */
static inline int
covers(const uint64_t *a, const uint64_t *b, const uint64_t *g, Py_ssize_t n)
{
    uint64_t carry = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        uint64_t s = a[i] + b[i], c1 = s < a[i], r = s + carry;
        carry = c1 | (r < s);
        if ((r & g[i]) != g[i])
            return 0;
    }
    return 1;
}

/* (a - b) & g == g */
static inline int
below(const uint64_t *a, const uint64_t *b, const uint64_t *g, Py_ssize_t n)
{
    uint64_t borrow = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        uint64_t d = a[i] - b[i], b1 = a[i] < b[i], r = d - borrow;
        borrow = b1 | (d < borrow);
        if ((r & g[i]) != g[i])
            return 0;
    }
    return 1;
}

static int
check_list(PyObject *o, const char *name)
{
    if (PyList_CheckExact(o))
        return 0;
    PyErr_Format(PyExc_TypeError, "Expander.expand: %s must be a list, not %.100s", name, Py_TYPE(o)->tp_name);
    return -1;
}

/* Append and give up the reference; -1 on error. */
static inline int
append_new(PyObject *list, PyObject *obj)
{
    if (obj == NULL)
        return -1;
    int r = PyList_Append(list, obj);
    Py_DECREF(obj);
    return r;
}

/* The enabled set of new state c2 reached by t from a state with enabled set e. */
static void
enabled_after(const Expander *x, Py_ssize_t t, const uint64_t *e, const uint64_t *c2, uint64_t *e2)
{
    Py_ssize_t nw = x->nw, ne = x->ne;
    for (Py_ssize_t i = 0; i < ne; i++)
        e2[i] = e[i] & x->keep[t * ne + i];
    for (Py_ssize_t k = x->rt_ptr[t]; k < x->rt_ptr[t + 1]; k++) {
        int32_t u = x->rt[k];
        if (covers(c2, x->add + u * nw, x->guard, nw)
            && (!x->capped[u] || below(x->upper + u * nw, c2, x->guard, nw)))
            e2[u >> 6] |= (uint64_t)1 << (u & 63);
    }
}

/* One edge (src, t): 0 done, 1 overflow ("widen"), -1 error. */
static int
edge(Expander *x, Py_ssize_t t, PyObject *src, const uint64_t *c, const uint64_t *e, uint64_t *c2, uint64_t *e2,
     Py_ssize_t base, Py_ssize_t *nxt, PyObject **lists, int store_edges)
{
    PyObject *codes = lists[0], *prov_parent = lists[1], *prov_pt = lists[2], *nen = lists[3];
    PyObject *tg = lists[5], *tt = lists[6];
    Py_ssize_t nw = x->nw, j;
    add_words(c2, c, x->delta + t * nw, nw);
    Py_ssize_t slot = find(x, c2, &j);
    PyObject *tobj = x->t_obj[t];
    if (j < 0) {
        for (Py_ssize_t i = 0; i < nw; i++)
            if (c2[i] & x->guard[i])
                return 1;
        j = (*nxt)++;
        enabled_after(x, t, e, c2, e2);
        if (insert(x, slot, c2, j) < 0 || append_new(codes, from_words(c2, nw)) < 0
            || PyList_Append(prov_parent, src) < 0 || PyList_Append(prov_pt, tobj) < 0
            || append_new(nen, from_words(e2, x->ne)) < 0)
            return -1;
    }
    else if (j >= base) {  /* a state of this level: its parent is by the smallest transition */
        if (j >= PyList_GET_SIZE(prov_pt) || j >= PyList_GET_SIZE(prov_parent)) {
            PyErr_SetString(PyExc_IndexError, "Expander.expand: a state id past prov_pt");
            return -1;
        }
        long old = PyLong_AsLong(PyList_GET_ITEM(prov_pt, j));
        if (old == -1 && PyErr_Occurred())
            return -1;
        if (t < old) {
            Py_INCREF(src);
            PyList_SetItem(prov_parent, j, src);
            Py_INCREF(tobj);
            PyList_SetItem(prov_pt, j, tobj);
        }
    }
    if (store_edges && (append_new(tg, PyLong_FromSsize_t(j)) < 0 || PyList_Append(tt, tobj) < 0))
        return -1;
    return 0;
}

/* expand(frontier, frontier_en, b0, b1, lo, base, nxt, codes, prov_parent, prov_pt, nen, degrees, tg, tt,
 *        store_edges) -> next provisional id, or -1 when a successor overflows a field. */
static PyObject *
Expander_expand(Expander *x, PyObject *const *args, Py_ssize_t nargs)
{
    if (x->ids == NULL) {
        PyErr_SetString(PyExc_TypeError, "Expander: not initialised");
        return NULL;
    }
    if (nargs != 15) {
        PyErr_Format(PyExc_TypeError, "Expander.expand takes 15 arguments (%zd given)", nargs);
        return NULL;
    }
    PyObject *frontier = args[0], *frontier_en = args[1];
    Py_ssize_t b0 = PyLong_AsSsize_t(args[2]), b1 = PyLong_AsSsize_t(args[3]);
    Py_ssize_t lo = PyLong_AsSsize_t(args[4]), base = PyLong_AsSsize_t(args[5]);
    Py_ssize_t nxt = PyLong_AsSsize_t(args[6]);
    PyObject *lists[7] = {args[7], args[8], args[9], args[10], args[11], args[12], args[13]};
    static const char *names[7] = {"codes", "prov_parent", "prov_pt", "nen", "degrees", "tg", "tt"};
    int store_edges = PyObject_IsTrue(args[14]);
    if (PyErr_Occurred())
        return NULL;
    if (check_list(frontier, "frontier") || check_list(frontier_en, "frontier_en"))
        return NULL;
    for (int i = 0; i < 7; i++)
        if (check_list(lists[i], names[i]))
            return NULL;
    if (b0 < 0 || b0 > b1 || b1 > PyList_GET_SIZE(frontier) || b1 > PyList_GET_SIZE(frontier_en)) {
        PyErr_SetString(PyExc_IndexError, "Expander.expand: block outside the frontier");
        return NULL;
    }
    Py_ssize_t nw = x->nw, ne = x->ne;
    uint64_t c[nw], c2[nw], e[ne], e2[ne];
    for (Py_ssize_t i = b0; i < b1; i++) {
        if (to_words(PyList_GET_ITEM(frontier, i), c, nw) < 0 || to_words(PyList_GET_ITEM(frontier_en, i), e, ne) < 0)
            return NULL;
        Py_ssize_t degree = 0;
        for (Py_ssize_t k = 0; k < ne; k++)
            degree += __builtin_popcountll(e[k]);
        if (append_new(lists[4], PyLong_FromSsize_t(degree)) < 0)
            return NULL;
        PyObject *src = PyLong_FromSsize_t(lo + i);
        if (src == NULL)
            return NULL;
        int r = 0;
        for (Py_ssize_t k = 0; r == 0 && k < ne; k++) {  /* enabled transitions, lowest first */
            for (uint64_t m = e[k]; r == 0 && m; m &= m - 1) {
                Py_ssize_t t = k * 64 + __builtin_ctzll(m);
                r = t < x->n_t ? edge(x, t, src, c, e, c2, e2, base, &nxt, lists, store_edges)
                               : (PyErr_SetString(PyExc_ValueError, "Expander.expand: an enabled bit past n_t"), -1);
            }
        }
        Py_DECREF(src);
        if (r < 0)
            return NULL;
        if (r == 1)
            return PyLong_FromLong(-1);
    }
    return PyLong_FromSsize_t(nxt);
}

/* ints(values) -> bytearray: the ints of a list as native int64 (numpy's list scan costs ~10x more). */
static PyObject *
ints(PyObject *module, PyObject *values)
{
    (void)module;
    if (!PyList_CheckExact(values)) {
        PyErr_SetString(PyExc_TypeError, "ints: values must be a list");
        return NULL;
    }
    Py_ssize_t n = PyList_GET_SIZE(values);
    PyObject *out = PyByteArray_FromStringAndSize(NULL, n * 8);
    if (out == NULL)
        return NULL;
    int64_t *w = (int64_t *)PyByteArray_AS_STRING(out);
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *v = PyList_GET_ITEM(values, i);
        long long x = PyLong_Check(v) ? PyLong_AsLongLong(v) : (PyErr_SetString(PyExc_TypeError, "ints: not an int"), -1);
        if (x == -1 && PyErr_Occurred()) {
            Py_DECREF(out);
            return NULL;
        }
        w[i] = (int64_t)x;
    }
    return out;
}

/* join_codes(codes, nbytes) -> bytes: b"".join(c.to_bytes(nbytes, "little") for c in codes). */
static PyObject *
join_codes(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    (void)module;
    if (nargs != 2 || !PyList_CheckExact(args[0])) {
        PyErr_SetString(PyExc_TypeError, "join_codes(codes: list, nbytes: int)");
        return NULL;
    }
    PyObject *codes = args[0];
    Py_ssize_t nb = PyLong_AsSsize_t(args[1]), n = PyList_GET_SIZE(codes);
    if (nb == -1 && PyErr_Occurred())
        return NULL;
    if (nb < 1) {
        PyErr_SetString(PyExc_ValueError, "join_codes: nbytes must be >= 1");
        return NULL;
    }
    PyObject *out = PyBytes_FromStringAndSize(NULL, n * nb);
    if (out == NULL)
        return NULL;
    unsigned char *p = (unsigned char *)PyBytes_AS_STRING(out);
    Py_ssize_t nw = (nb + 7) / 8;
    uint64_t w[nw];
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *c = PyList_GET_ITEM(codes, i);
        if (to_words(c, w, nw) < 0) {
            Py_DECREF(out);
            return NULL;
        }
        for (Py_ssize_t k = nb; k < nw * 8; k++) {
            if (((unsigned char *)w)[k]) {
                PyErr_SetString(PyExc_OverflowError, "join_codes: a code is wider than nbytes");
                Py_DECREF(out);
                return NULL;
            }
        }
        memcpy(p + i * nb, w, (size_t)nb);
    }
    return out;
}

static PyMethodDef module_methods[] = {
    {"ints", (PyCFunction)ints, METH_O, "ints(values: list[int]) -> bytearray of native int64."},
    {"join_codes", (PyCFunction)(void (*)(void))join_codes, METH_FASTCALL,
     "join_codes(codes, nbytes) -> b''.join(c.to_bytes(nbytes, 'little') for c in codes)."},
    {NULL, NULL, 0, NULL},
};

static PyMethodDef Expander_methods[] = {
    {"rebuild", (PyCFunction)Expander_rebuild, METH_O, "rebuild(codes): the visited set becomes {codes[i]: i}."},
    {"expand", (PyCFunction)(void (*)(void))Expander_expand, METH_FASTCALL,
     "expand(frontier, frontier_en, b0, b1, lo, base, nxt, codes, prov_parent, prov_pt, nen, degrees, tg, tt,\n"
     "       store_edges) -> the next provisional id, or -1 when a successor overflows a field."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject ExpanderType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "petri_imitation.analysis._scalar_kernel.Expander",
    .tp_basicsize = sizeof(Expander),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "One field width's successor rules and the visited set of the scalar explorer.",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Expander_init,
    .tp_dealloc = (destructor)Expander_dealloc,
    .tp_methods = Expander_methods,
};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, .m_name = "_scalar_kernel",
    .m_doc = "The scalar explorer's frontier expansion, compiled (optional; see _explore_scalar.py).",
    .m_size = -1,
    .m_methods = module_methods,
};

PyMODINIT_FUNC
PyInit__scalar_kernel(void)
{
#if PY_BIG_ENDIAN
    PyErr_SetString(PyExc_ImportError, "_scalar_kernel: little-endian machines only");
    return NULL;
#else
    if (PyType_Ready(&ExpanderType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (m == NULL)
        return NULL;
    Py_INCREF(&ExpanderType);
    if (PyModule_AddObject(m, "Expander", (PyObject *)&ExpanderType) < 0) {
        Py_DECREF(&ExpanderType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
#endif
}
