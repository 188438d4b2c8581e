/*
 * ogr_focusline.cpp: the OGR driver plugin "FocusLine". GDAL's driver API
 * is C++ only, so this is the one C++ file of focusline: a shim that
 * adapts GDALDataset and OGRLayer to the C view of focusline_view.h, where
 * all the logic is. Spatial and attribute filtering are OGR's own
 * (OGRLayer::FilterGeometry, the attribute query pushed to the source).
 */
#include "focusline_view.h"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <vector>

namespace
{

class FocusLineLayer final : public OGRLayer
{
    fl_view_layer *layer_;
    OGRFeatureDefn *defn_;

  public:
    explicit FocusLineLayer(fl_view_layer *layer)
        : layer_(layer), defn_(OGRFeatureDefn::FromHandle(fl_view_layer_defn(layer)))
    {
        SetDescription(fl_view_layer_name(layer));
    }

    OGRFeatureDefn *GetLayerDefn() override { return defn_; }

    void ResetReading() override { fl_view_layer_reset(layer_); }

    OGRFeature *GetNextFeature() override
    {
        for (;;) {
            OGRFeature *f = OGRFeature::FromHandle(fl_view_layer_next(layer_));
            if (f == nullptr)
                return nullptr;
            if (m_poFilterGeom == nullptr || FilterGeometry(f->GetGeomFieldRef(m_iGeomFieldFilter)))
                return f;
            delete f;
        }
    }

    OGRFeature *GetFeature(GIntBig fid) override
    {
        return OGRFeature::FromHandle(fl_view_layer_get(layer_, fid));
    }

    GIntBig GetFeatureCount(int force) override
    {
        if (m_poFilterGeom != nullptr)
            return OGRLayer::GetFeatureCount(force);
        return fl_view_layer_feature_count(layer_, force);
    }

    /* Attributes are not changed by the warp: the source filters them. */
    OGRErr SetAttributeFilter(const char *where) override
    {
        CPLFree(m_pszAttrQueryString);
        m_pszAttrQueryString = where ? CPLStrdup(where) : nullptr;
        return fl_view_layer_set_attribute_filter(layer_, where);
    }

    int TestCapability(const char *cap) override
    {
        if (EQUAL(cap, OLCFastFeatureCount))
            return m_poFilterGeom == nullptr && fl_view_layer_feature_count(layer_, FALSE) >= 0;
        if (EQUAL(cap, OLCRandomRead))
            return fl_view_layer_random_read(layer_);
        return EQUAL(cap, OLCStringsAsUTF8);
    }
};

class FocusLineDataset final : public GDALDataset
{
    fl_view *view_ = nullptr;
    std::vector<std::unique_ptr<FocusLineLayer>> layers_;

  public:
    explicit FocusLineDataset(fl_view *view) : view_(view)
    {
        for (int i = 0; i < fl_view_layer_count(view); i++)
            layers_.emplace_back(new FocusLineLayer(fl_view_layer_at(view, i)));
    }

    ~FocusLineDataset() override
    {
        layers_.clear();
        fl_view_close(view_);
    }

    int GetLayerCount() override { return static_cast<int>(layers_.size()); }

    OGRLayer *GetLayer(int i) override
    {
        return i >= 0 && i < GetLayerCount() ? layers_[static_cast<size_t>(i)].get() : nullptr;
    }

    int TestCapability(const char *) override { return FALSE; }

    static int Identify(GDALOpenInfo *info)
    {
        return fl_view_identify(info->pszFilename, reinterpret_cast<const char *>(info->pabyHeader),
                                info->nHeaderBytes);
    }

    static GDALDataset *Open(GDALOpenInfo *info)
    {
        if (!Identify(info))
            return nullptr;
        if (info->eAccess == GA_Update) {
            CPLError(CE_Failure, CPLE_NotSupported,
                     "FocusLine: a warped map is read-only, it cannot be opened for update");
            return nullptr;
        }
        fl_view *view = fl_view_open(info->pszFilename);
        if (view == nullptr)
            return nullptr;
        auto *ds = new FocusLineDataset(view);
        ds->SetDescription(info->pszFilename);
        return ds;
    }
};

} // namespace

extern "C" CPL_DLL void RegisterOGRFocusLine();

void RegisterOGRFocusLine()
{
    if (!GDAL_CHECK_VERSION("FocusLine"))
        return;
    if (GDALGetDriverByName("FocusLine") != nullptr)
        return;
    auto *driver = new GDALDriver();
    driver->SetDescription("FocusLine");
    driver->SetMetadataItem(GDAL_DCAP_VECTOR, "YES");
    driver->SetMetadataItem(GDAL_DMD_LONGNAME, "Focus Line warped map (focusline)");
    driver->SetMetadataItem(GDAL_DMD_EXTENSIONS, "flmap");
    driver->SetMetadataItem(GDAL_DMD_CONNECTION_PREFIX, "FOCUSLINE:");
    driver->SetMetadataItem(GDAL_DCAP_VIRTUALIO, "YES");
    driver->SetMetadataItem(GDAL_DMD_HELPTOPIC, "docs/driver.rst of focusline");
    driver->pfnIdentify = FocusLineDataset::Identify;
    driver->pfnOpen = FocusLineDataset::Open;
    GetGDALDriverManager()->RegisterDriver(driver);
}
