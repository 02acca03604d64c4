/* plplot_lazy.c - PLplot bound on the first figure instead of at program start.
 *
 * Loading PLplot (with its fonts, shapefile, contouring and interpolation libraries) costs a
 * few milliseconds of every process, and most ptsim commands draw nothing. So pt_io does not
 * link PLplot: this file defines the PLplot functions plot.c calls, with the declarations of
 * <plplot.h>, each forwarding to the real function of the PLplot library (soname
 * PTI_PLPLOT_SONAME, set by the build), which is loaded the first time a figure is drawn.
 * The table of addresses is written once under pthread_once and only read afterwards.
 *
 * plot.c asks pti_plplot_load first and reports a library that cannot be loaded as an error
 * (with the loader's message); after that every forwarder has its function. A new PLplot call
 * in plot.c needs one entry in PTI_PLPLOT_FUNCTIONS and a forwarder below, or the link fails.
 * The forwarders follow the declarations of <plplot.h> (PLplot 5.15). */
#include <dlfcn.h>
#include <plplot.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "io_internal.h"

#ifndef PTI_PLPLOT_SONAME
#define PTI_PLPLOT_SONAME "libplplot.so.17"
#endif

#define PTI_PLPLOT_FUNCTIONS(X)                                                                        \
    X(c_pl_setcontlabelformat) X(c_pl_setcontlabelparam) X(c_pladv) X(c_plbox) X(c_plcol0)             \
    X(c_plcont) X(c_plend1) X(c_plfill) X(c_plfontld) X(c_plgvpw) X(c_plinit) X(c_pllab)               \
    X(c_pllegend) X(c_plline) X(c_pllsty) X(c_plmtex) X(c_plpoin) X(c_plptex) X(plsabort)              \
    X(c_plschr) X(c_plscol0) X(c_plscol0a) X(c_plsdev) X(c_plsetopt) X(plsexit) X(plsfile)             \
    X(c_plsfnam) X(c_plspage) X(c_plsstrm) X(c_plssym) X(c_plvpor) X(c_plwidth) X(c_plwind) X(pltr1)   \
    X(plAlloc2dGrid) X(plFree2dGrid) X(c_plgchr) X(c_plgspa)

typedef struct plplot_table {
#define PTI_MEMBER(name) __typeof__(&name) name;
    PTI_PLPLOT_FUNCTIONS(PTI_MEMBER)
#undef PTI_MEMBER
} plplot_table;

static plplot_table table; /* written once by bind_table, read-only afterwards */
static char load_error[256];
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static void bind_table(void)
{
    void *lib = dlopen(PTI_PLPLOT_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *e = dlerror();
        snprintf(load_error, sizeof load_error, "%s", e ? e : "cannot load " PTI_PLPLOT_SONAME);
        return;
    }
    /* the library stays loaded for the life of the process (never dlclose'd) */
#define PTI_BIND(name)                                                                                 \
    {                                                                                                  \
        void *sym = dlsym(lib, #name);                                                                 \
        if (!sym && !load_error[0])                                                                    \
            snprintf(load_error, sizeof load_error, "%s: no symbol %s", PTI_PLPLOT_SONAME, #name);     \
        memcpy(&table.name, &sym, sizeof table.name); /* object to function pointer, as POSIX allows */\
    }
    PTI_PLPLOT_FUNCTIONS(PTI_BIND)
#undef PTI_BIND
}

const char *pti_plplot_load(void)
{
    pthread_once(&table_once, bind_table);
    return load_error[0] ? load_error : NULL;
}

/* one forwarder per function: the parameter list of <plplot.h>, then the call; plot.c calls
 * none of them before pti_plplot_load succeeded */
#define PTI_FORWARD(ret, name, params, args)                                                           \
    ret name params                                                                                    \
    {                                                                                                  \
        return table.name args;                                                                        \
    }
#define PTI_FORWARD_VOID(name, params, args)                                                           \
    void name params                                                                                   \
    {                                                                                                  \
        table.name args;                                                                               \
    }

PTI_FORWARD_VOID(c_pl_setcontlabelformat, (PLINT lexp, PLINT sigdig), (lexp, sigdig))
PTI_FORWARD_VOID(c_pl_setcontlabelparam, (PLFLT offset, PLFLT size, PLFLT spacing, PLINT active), (offset, size,
                                         spacing, active))
PTI_FORWARD_VOID(c_pladv, (PLINT page), (page))
PTI_FORWARD_VOID(c_plbox, (PLCHAR_VECTOR xopt, PLFLT xtick, PLINT nxsub, PLCHAR_VECTOR yopt, PLFLT ytick, PLINT
                          nysub), (xopt, xtick, nxsub, yopt, ytick, nysub))
PTI_FORWARD_VOID(c_plcol0, (PLINT icol0), (icol0))
PTI_FORWARD_VOID(c_plcont, (PLFLT_MATRIX f, PLINT nx, PLINT ny, PLINT kx, PLINT lx, PLINT ky, PLINT ly, PLFLT_VECTOR
                           clevel, PLINT nlevel, PLTRANSFORM_callback pltr, PLPointer pltr_data), (f, nx, ny, kx,
                           lx, ky, ly, clevel, nlevel, pltr, pltr_data))
PTI_FORWARD_VOID(c_plend1, (void), ())
PTI_FORWARD_VOID(c_plfill, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y), (n, x, y))
PTI_FORWARD_VOID(c_plfontld, (PLINT fnt), (fnt))
PTI_FORWARD_VOID(c_plgvpw, (PLFLT_NC_SCALAR p_xmin, PLFLT_NC_SCALAR p_xmax, PLFLT_NC_SCALAR p_ymin, PLFLT_NC_SCALAR
                           p_ymax), (p_xmin, p_xmax, p_ymin, p_ymax))
PTI_FORWARD_VOID(c_plinit, (void), ())
PTI_FORWARD_VOID(c_pllab, (PLCHAR_VECTOR xlabel, PLCHAR_VECTOR ylabel, PLCHAR_VECTOR tlabel), (xlabel, ylabel,
                          tlabel))
PTI_FORWARD_VOID(c_pllegend, (PLFLT_NC_SCALAR p_legend_width, PLFLT_NC_SCALAR p_legend_height, PLINT opt, PLINT
                             position, PLFLT x, PLFLT y, PLFLT plot_width, PLINT bg_color, PLINT bb_color, PLINT
                             bb_style, PLINT nrow, PLINT ncolumn, PLINT nlegend, PLINT_VECTOR opt_array, PLFLT
                             text_offset, PLFLT text_scale, PLFLT text_spacing, PLFLT text_justification,
                             PLINT_VECTOR text_colors, PLCHAR_MATRIX text, PLINT_VECTOR box_colors, PLINT_VECTOR
                             box_patterns, PLFLT_VECTOR box_scales, PLFLT_VECTOR box_line_widths, PLINT_VECTOR
                             line_colors, PLINT_VECTOR line_styles, PLFLT_VECTOR line_widths, PLINT_VECTOR
                             symbol_colors, PLFLT_VECTOR symbol_scales, PLINT_VECTOR symbol_numbers, PLCHAR_MATRIX
                             symbols), (p_legend_width, p_legend_height, opt, position, x, y, plot_width, bg_color,
                             bb_color, bb_style, nrow, ncolumn, nlegend, opt_array, text_offset, text_scale,
                             text_spacing, text_justification, text_colors, text, box_colors, box_patterns,
                             box_scales, box_line_widths, line_colors, line_styles, line_widths, symbol_colors,
                             symbol_scales, symbol_numbers, symbols))
PTI_FORWARD_VOID(c_plline, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y), (n, x, y))
PTI_FORWARD_VOID(c_pllsty, (PLINT lin), (lin))
PTI_FORWARD_VOID(c_plmtex, (PLCHAR_VECTOR side, PLFLT disp, PLFLT pos, PLFLT just, PLCHAR_VECTOR text), (side, disp,
                           pos, just, text))
PTI_FORWARD_VOID(c_plpoin, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y, PLINT code), (n, x, y, code))
PTI_FORWARD_VOID(c_plptex, (PLFLT x, PLFLT y, PLFLT dx, PLFLT dy, PLFLT just, PLCHAR_VECTOR text), (x, y, dx, dy,
                           just, text))
PTI_FORWARD_VOID(plsabort, (void ( *handler )( PLCHAR_VECTOR )), (handler))
PTI_FORWARD_VOID(c_plschr, (PLFLT def, PLFLT scale), (def, scale))
PTI_FORWARD_VOID(c_plscol0, (PLINT icol0, PLINT r, PLINT g, PLINT b), (icol0, r, g, b))
PTI_FORWARD_VOID(c_plscol0a, (PLINT icol0, PLINT r, PLINT g, PLINT b, PLFLT alpha), (icol0, r, g, b, alpha))
PTI_FORWARD_VOID(c_plsdev, (PLCHAR_VECTOR devname), (devname))
PTI_FORWARD(PLINT, c_plsetopt, (PLCHAR_VECTOR opt, PLCHAR_VECTOR optarg), (opt, optarg))
PTI_FORWARD_VOID(plsexit, (int ( *handler )( PLCHAR_VECTOR )), (handler))
PTI_FORWARD_VOID(plsfile, (FILE *file), (file))
PTI_FORWARD_VOID(c_plsfnam, (PLCHAR_VECTOR fnam), (fnam))
PTI_FORWARD_VOID(c_plspage, (PLFLT xp, PLFLT yp, PLINT xleng, PLINT yleng, PLINT xoff, PLINT yoff), (xp, yp, xleng,
                            yleng, xoff, yoff))
PTI_FORWARD_VOID(c_plsstrm, (PLINT strm), (strm))
PTI_FORWARD_VOID(c_plssym, (PLFLT def, PLFLT scale), (def, scale))
PTI_FORWARD_VOID(c_plvpor, (PLFLT xmin, PLFLT xmax, PLFLT ymin, PLFLT ymax), (xmin, xmax, ymin, ymax))
PTI_FORWARD_VOID(c_plwidth, (PLFLT width), (width))
PTI_FORWARD_VOID(c_plwind, (PLFLT xmin, PLFLT xmax, PLFLT ymin, PLFLT ymax), (xmin, xmax, ymin, ymax))
PTI_FORWARD_VOID(pltr1, (PLFLT x, PLFLT y, PLFLT_NC_SCALAR tx, PLFLT_NC_SCALAR ty, PLPointer pltr_data), (x, y, tx,
                        ty, pltr_data))
PTI_FORWARD_VOID(plAlloc2dGrid, (PLFLT_NC_MATRIX * f, PLINT nx, PLINT ny), (f, nx, ny))
PTI_FORWARD_VOID(plFree2dGrid, (PLFLT_NC_MATRIX f, PLINT nx, PLINT ny), (f, nx, ny))
PTI_FORWARD_VOID(c_plgchr, (PLFLT_NC_SCALAR p_def, PLFLT_NC_SCALAR p_ht), (p_def, p_ht))
PTI_FORWARD_VOID(c_plgspa, (PLFLT_NC_SCALAR xmin, PLFLT_NC_SCALAR xmax, PLFLT_NC_SCALAR ymin, PLFLT_NC_SCALAR ymax),
                 (xmin, xmax, ymin, ymax))
